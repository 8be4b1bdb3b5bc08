//! Fork-join inside a stage, on rayon's pool only where the caller already runs on it.
//!
//! [`assess`](crate::assessment::assess) puts its concurrent work on the pool; the code below it splits
//! further with [`join`], which runs both halves concurrently on a pool thread and one after the other
//! anywhere else (a serial assessment, a test, a bench). So a serial caller never touches the pool, and
//! a split never changes a result: each half computes what it computed before, in the same order.

use crate::{Axis, Xyz};

/// `(a(), b())`, concurrently when the calling thread is one of rayon's.
pub fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    if rayon::current_thread_index().is_some() {
        rayon::join(a, b)
    } else {
        (a(), b())
    }
}

/// `f` for each axis, the three concurrently when on the pool (see [`join`]).
pub fn per_axis<T: Send>(f: impl Fn(Axis) -> T + Sync) -> Xyz<T> {
    let (x, (y, z)) = join(|| f(Axis::X), || join(|| f(Axis::Y), || f(Axis::Z)));
    Xyz::new(x, y, z)
}

/// Samples per piece of an element-wise map: large enough that a task costs nothing beside its work.
const PIECE: usize = 1 << 18;

/// `f` on every sample of `samples` in place, in pieces spread over the pool when on it (an
/// element-wise map gives the same values whatever the split).
pub fn map_in_place(samples: &mut [f32], f: &(impl Fn(f32) -> f32 + Sync)) {
    if samples.len() <= PIECE || rayon::current_thread_index().is_none() {
        for s in samples {
            *s = f(*s);
        }
        return;
    }
    let (a, b) = samples.split_at_mut(samples.len() / 2);
    rayon::join(|| map_in_place(a, f), || map_in_place(b, f));
}

/// Runs `f` on rayon's pool (the calling thread waits), so the [`join`]s below it split.
pub fn on_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| f())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joins_split_only_on_the_pool() {
        let off = join(rayon::current_thread_index, rayon::current_thread_index);
        assert_eq!(off, (None, None));
        let on = on_pool(|| join(rayon::current_thread_index, rayon::current_thread_index));
        assert!(on.0.is_some() && on.1.is_some());
    }

    #[test]
    fn a_split_map_equals_the_plain_loop() {
        let mut v: Vec<f32> = (0..(3 * PIECE + 17)).map(|i| (i as f32).sin()).collect();
        let want: Vec<f32> = v.iter().map(|&s| s * 3.0 - 1.0).collect();
        on_pool(|| map_in_place(&mut v, &|s| s * 3.0 - 1.0));
        assert_eq!(v, want);
    }
}
