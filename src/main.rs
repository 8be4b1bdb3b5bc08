fn main() {
    println!("spinedose");
}
