//! The parallel blocks against the sequential reader, end to end through the CSV reader and `assemble`:
//! the same samples to the bit, the same warnings and the same located errors (physical line numbers),
//! with tiny blocks so that rows, CRLF pairs, comments and faults fall on every side of a boundary.

use super::parallel::{MERGED, Tuning};
use super::read_csv_tuned;
use super::tests::Chunks;
use crate::Axis;
use crate::ingest::lines::LONGEST_LINE;
use crate::ingest::{Decoded, Format, IngestError, IngestErrorKind, IngestOptions, assemble};
use proptest::prelude::*;
use std::io::Read;

type Outcome = Result<Decoded, IngestError>;

/// Never hands off: today's reader.
const SEQUENTIAL: Tuning = Tuning {
    min_bytes: u64::MAX,
    block: 1 << 20,
    min_threads: 1,
};

/// Hands off as soon as the resolution rows are read, to blocks of `block` bytes.
fn blocks_of(block: usize) -> Tuning {
    Tuning {
        min_bytes: 0,
        block,
        min_threads: 1,
    }
}

/// Decodes `reader` as `decode` does a CSV file; also returns the first line of every block merged.
fn decode_tuned(reader: impl Read, options: &IngestOptions, tuning: Tuning) -> (Outcome, Vec<u64>) {
    MERGED.with(|m| m.borrow_mut().clear());
    let got = read_csv_tuned(reader, options, tuning).and_then(|(columns, units, time)| {
        assemble(columns, units, time, None, Format::Csv, options)
    });
    (got, MERGED.with(|m| m.take()))
}

/// Equal outcomes, and equal sample bits (`==` on f32 takes −0 for 0).
fn same(par: &Outcome, seq: &Outcome) -> Result<(), String> {
    if par != seq {
        return Err(format!("parallel {par:?}\nsequential {seq:?}"));
    }
    if let (Ok(p), Ok(s)) = (par, seq) {
        for axis in Axis::ALL {
            let bits = |d: &Decoded| -> Vec<u32> {
                d.recording.axis(axis).iter().map(|v| v.to_bits()).collect()
            };
            if bits(p) != bits(s) {
                return Err(format!("{axis:?}: the sample bits differ"));
            }
        }
    }
    Ok(())
}

fn options(resample_irregular: bool) -> IngestOptions {
    IngestOptions {
        file_name: Some("t.csv".into()),
        resample_irregular,
        ..IngestOptions::default()
    }
}

/// How the time column steps.
#[derive(Clone, Copy, Debug)]
enum Stamps {
    /// 1 kHz, 6 decimals: one step bin, every row on the fast step.
    Regular,
    /// 400 Hz rounded to ms: steps of 2 and 3 ms, the step leaves its bin every other row.
    Rounded,
    /// 1 kHz with 3 % jitter on odd rows: irregular.
    Jitter,
    /// 1 kHz, no decimal mark: no row is plain, every line goes through the general path.
    Integer,
}

/// A line put in before data row `at` (or a change to that row).
#[derive(Clone, Debug)]
enum Extra {
    Comment,
    Blank,
    Whitespace,
    /// The row's cells joined by ", " (the general path reads it).
    Spaced,
    /// One cell of the row in quotes.
    Quoted,
    /// A cell that is not a number.
    Text,
    EmptyCell,
    /// Beyond the f32 range.
    Huge,
    /// The previous row's time again.
    Duplicate,
    /// A time before the previous row's.
    Backwards,
    /// A missing sample: the time jumps by two steps.
    Gap,
    /// Three cells.
    Short,
}

/// Lines and cells every reader takes.
fn harmless() -> impl Strategy<Value = Extra> {
    prop_oneof![
        Just(Extra::Comment),
        Just(Extra::Blank),
        Just(Extra::Whitespace),
        Just(Extra::Spaced),
        Just(Extra::Quoted),
    ]
}

/// Faults (a gap only with resampling off).
fn fault() -> impl Strategy<Value = Extra> {
    prop_oneof![
        Just(Extra::Text),
        Just(Extra::EmptyCell),
        Just(Extra::Huge),
        Just(Extra::Duplicate),
        Just(Extra::Backwards),
        Just(Extra::Gap),
        Just(Extra::Short),
    ]
}

/// A generated file.
#[derive(Clone, Debug)]
struct Spec {
    header: Option<&'static str>,
    rows: usize,
    stamps: Stamps,
    /// 0: LF, 1: CRLF, 2: CRLF on every third line.
    eol: u8,
    final_newline: bool,
    extras: Vec<(usize, Extra)>,
}

fn time(stamps: Stamps, i: usize) -> String {
    match stamps {
        Stamps::Regular => format!("{:.6}", i as f64 / 1000.0),
        Stamps::Rounded => format!("{:.3}", (i as f64 * 2.5).floor() / 1000.0),
        Stamps::Jitter => format!("{:.6}", (i as f64 + 0.03 * (i % 2) as f64) / 1000.0),
        Stamps::Integer => format!("{i}"),
    }
}

impl Spec {
    fn text(&self) -> String {
        let mut lines: Vec<String> = Vec::new();
        lines.push("# a logger's note".into());
        if let Some(h) = self.header {
            lines.push(h.into());
        }
        let mut shift = 0usize;
        for i in 0..self.rows {
            let mut t = time(self.stamps, i + shift);
            let v = |k: f64| format!("{:.6}", (k * i as f64).sin() * 3.0 - 0.2);
            let mut cells = vec![String::new(), v(0.1), v(0.37), v(0.71)];
            let mut sep = ",";
            for (_, e) in self.extras.iter().filter(|(at, _)| *at == i) {
                match e {
                    Extra::Comment => lines.push("# marker".into()),
                    Extra::Blank => lines.push(String::new()),
                    Extra::Whitespace => lines.push("  \t".into()),
                    Extra::Spaced => sep = ", ",
                    Extra::Quoted => cells[2] = format!("\"{}\"", cells[2]),
                    Extra::Text => cells[3] = "abc".into(),
                    Extra::EmptyCell => cells[1] = String::new(),
                    Extra::Huge => cells[2] = "1e39".into(),
                    Extra::Duplicate if i > 0 => t = time(self.stamps, i + shift - 1),
                    Extra::Backwards if i > 1 => t = time(self.stamps, i + shift - 2),
                    Extra::Gap => {
                        shift += 1;
                        t = time(self.stamps, i + shift);
                    }
                    Extra::Short => {
                        cells.pop();
                    }
                    Extra::Duplicate | Extra::Backwards => {}
                }
            }
            cells[0] = t;
            lines.push(cells.join(sep));
        }
        let mut out = String::new();
        let n = lines.len();
        for (k, line) in lines.into_iter().enumerate() {
            out.push_str(&line);
            if k + 1 < n || self.final_newline {
                let crlf = self.eol == 1 || (self.eol == 2 && k % 3 == 0);
                out.push_str(if crlf { "\r\n" } else { "\n" });
            }
        }
        out
    }
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        prop_oneof![Just(Some("t,x,y,z")), Just(Some("time,z,y,x")), Just(None)],
        1000usize..1700,
        prop_oneof![
            4 => Just(Stamps::Regular),
            2 => Just(Stamps::Rounded),
            1 => Just(Stamps::Jitter),
            1 => Just(Stamps::Integer),
        ],
        0u8..3,
        any::<bool>(),
        prop::collection::vec((0usize..1700, harmless()), 0..10),
        // Mostly past the resolution rows, where the blocks read them.
        prop::collection::vec((950usize..1700, fault()), 0..3),
    )
        .prop_map(
            |(header, rows, stamps, eol, final_newline, mut extras, faults)| {
                extras.extend(faults);
                Spec {
                    header,
                    rows,
                    stamps,
                    eol,
                    final_newline,
                    extras,
                }
            },
        )
}

/// A reader handing out `chunk` bytes per call that fails once `fail_at` bytes are read.
struct Failing<'a> {
    data: &'a [u8],
    chunk: usize,
    fail_at: usize,
}

impl Read for Failing<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        if self.fail_at == 0 {
            return Err(std::io::Error::other("the disk went away"));
        }
        let n = self
            .chunk
            .min(out.len())
            .min(self.fail_at)
            .min(self.data.len());
        let (head, rest) = self.data.split_at(n);
        out[..n].copy_from_slice(head);
        self.data = rest;
        self.fail_at -= n;
        Ok(n)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(160))]

    #[test]
    fn blocks_decode_as_the_sequential_reader_does(
        spec in spec(),
        chunk in 200usize..5000,
        block in 16usize..400,
        resample in any::<bool>(),
        fail in prop::option::weighted(0.15, 0.5f64..1.0),
    ) {
        let text = spec.text();
        let bytes = text.as_bytes();
        let options = options(resample);
        let reader = |_: ()| Failing {
            data: bytes,
            chunk,
            fail_at: fail.map_or(usize::MAX, |f| (f * bytes.len() as f64) as usize),
        };
        let (seq, _) = decode_tuned(reader(()), &options, SEQUENTIAL);
        let (par, merged) = decode_tuned(reader(()), &options, blocks_of(block));
        if let Err(e) = same(&par, &seq) {
            return Err(TestCaseError::fail(e));
        }
        // The blocks did run: past the resolution rows and a refill, a few hundred rows are left.
        if seq.is_ok() && spec.rows >= 1300 {
            prop_assert!(merged.len() >= 2, "{} blocks", merged.len());
        }
    }
}

/// 1500 plain rows with comments and blank lines on both sides of the hand-off.
fn table(eol: &str) -> Vec<String> {
    let mut lines = vec!["t,x,y,z".to_string()];
    for i in 0..1500 {
        if i % 97 == 5 {
            lines.push("# marker".into());
        }
        if i % 131 == 7 {
            lines.push(String::new());
        }
        let v = |k: f64| format!("{:.6}", (k * i as f64).cos());
        lines.push(format!(
            "{:.6},{},{},{}",
            i as f64 / 1000.0,
            v(0.2),
            v(0.5),
            v(0.9)
        ));
    }
    lines.iter_mut().for_each(|l| l.push_str(eol));
    lines
}

#[test]
fn an_error_row_in_the_third_block_keeps_its_line() {
    for eol in ["\n", "\r\n"] {
        let lines = table(eol);
        let clean = lines.concat();
        let (ok, merged) = decode_tuned(
            Chunks(clean.as_bytes(), 1000),
            &options(false),
            blocks_of(64),
        );
        let ok = ok.unwrap();
        assert_eq!(ok.recording.len(), 1500);
        assert!(merged.len() > 10, "{merged:?}");
        // The first data row of the third block; a fault there changes no earlier cut.
        let is_row = |l: u64| lines[l as usize - 1].starts_with(|c: char| c.is_ascii_digit());
        let line = (merged[2]..merged[3]).find(|&l| is_row(l)).unwrap();
        assert!(line > 1000, "the hand-off comes after the resolution rows");
        let (before, after) = lines.split_at(line as usize - 1);
        let row = &after[0];
        let cells: Vec<&str> = row.trim_end().split(',').collect();
        assert_eq!(cells.len(), 4, "line {line} is a data row: {row:?}");
        for (fault, column, kind) in [
            (
                format!("{},{},abc,{}", cells[0], cells[1], cells[3]),
                3,
                IngestErrorKind::NotANumber,
            ),
            (
                format!("{},{},{},1e39", cells[0], cells[1], cells[2]),
                4,
                IngestErrorKind::NonFinite,
            ),
            (
                format!("0.5,{},{},{}", cells[1], cells[2], cells[3]),
                1,
                IngestErrorKind::NonMonotonicTime,
            ),
            (
                format!("{},{},{}", cells[0], cells[1], cells[2]),
                4,
                IngestErrorKind::TruncatedRow,
            ),
        ] {
            let text = format!("{}{fault}{eol}{}", before.concat(), after[1..].concat());
            let (par, merged_here) = decode_tuned(
                Chunks(text.as_bytes(), 1000),
                &options(false),
                blocks_of(64),
            );
            let (seq, _) = decode_tuned(Chunks(text.as_bytes(), 1000), &options(false), SEQUENTIAL);
            same(&par, &seq).unwrap();
            let e = par.unwrap_err();
            assert_eq!(
                (e.kind, e.line, e.column),
                (kind, Some(line), Some(column)),
                "{e}"
            );
            assert_eq!(merged_here.get(..3), merged.get(..3), "{eol:?} {fault}");
        }
    }
}

#[test]
fn a_gap_in_a_later_block_is_located_as_before() {
    // One missing sample past the hand-off: the irregular-stamp verdict names its line, and with
    // resampling the interpolated record is the same.
    let is_row = |l: &String| l.starts_with(|c: char| c.is_ascii_digit());
    let mut lines = table("\n");
    let drop = (1300..).find(|&k| is_row(&lines[k])).unwrap();
    lines.remove(drop);
    // The row after the missing one steps twice; it now sits where the missing one was.
    let gap_line = (drop..).find(|&k| is_row(&lines[k])).unwrap() as u64 + 1;
    let text = lines.concat();
    for resample in [false, true] {
        let (par, merged) = decode_tuned(
            Chunks(text.as_bytes(), 777),
            &options(resample),
            blocks_of(100),
        );
        let (seq, _) = decode_tuned(Chunks(text.as_bytes(), 777), &options(resample), SEQUENTIAL);
        same(&par, &seq).unwrap();
        assert!(merged.len() > 10);
        match par {
            Err(e) => {
                assert!(!resample);
                assert_eq!(
                    (e.kind, e.line),
                    (IngestErrorKind::TimestampGap, Some(gap_line)),
                    "{e}"
                );
            }
            Ok(d) => {
                assert!(resample);
                let codes: Vec<&str> = d.source.warnings.iter().map(|w| w.code.as_str()).collect();
                assert!(
                    codes.contains(&"irregular_timestamps_resampled"),
                    "{codes:?}"
                );
            }
        }
    }
}

#[test]
fn lines_too_long_are_refused_on_the_same_line() {
    let head = table("\n")[..1200].concat();
    let tail = table("\n")[1300..].concat();
    for (len, newline) in [
        (LONGEST_LINE - 1, true),
        (LONGEST_LINE, true),
        (LONGEST_LINE + 300, true),
        (LONGEST_LINE + 5, false),
    ] {
        let mut text = head.clone().into_bytes();
        text.resize(text.len() + len, b'a');
        if newline {
            text.push(b'\n');
            text.extend_from_slice(tail.as_bytes());
        }
        for (chunk, block) in [(4096, 64), (1 << 20, 1000), (3 << 20, 1 << 20)] {
            let (par, merged) =
                decode_tuned(Chunks(&text, chunk), &options(false), blocks_of(block));
            let (seq, _) = decode_tuned(Chunks(&text, chunk), &options(false), SEQUENTIAL);
            same(&par, &seq).unwrap();
            let e = par.unwrap_err();
            let kind = if len >= LONGEST_LINE {
                IngestErrorKind::LineTooLong
            } else {
                IngestErrorKind::NotANumber
            };
            assert_eq!(
                (e.kind, e.line),
                (kind, Some(1201)),
                "{len} {chunk} {block}: {e}"
            );
            // Small reads hand off within the 1200 rows: the blocks met the long line.
            assert!(
                chunk > head.len() || !merged.is_empty(),
                "{len} {chunk} {block}"
            );
        }
    }
}

#[test]
fn a_large_file_goes_to_the_pool_with_the_default_tuning() {
    // 17 MiB: past `min_bytes`, so `decode`'s own tuning hands off (when the pool has two threads).
    let mut text = String::from("t,x,y,z\n");
    let mut i = 0u64;
    while text.len() < 17 << 20 {
        let v = (i as f64 * 0.013).sin();
        text.push_str(&format!(
            "{:.6},{v:.6},{:.6},{:.6}\r\n",
            i as f64 / 1000.0,
            -v,
            9.8 + v
        ));
        i += 1;
    }
    let options = IngestOptions {
        size_hint_bytes: Some(text.len() as u64),
        ..options(false)
    };
    let (par, merged) = decode_tuned(text.as_bytes(), &options, Tuning::default());
    let (seq, _) = decode_tuned(text.as_bytes(), &options, SEQUENTIAL);
    same(&par, &seq).unwrap();
    assert_eq!(par.unwrap().recording.len() as u64, i);
    if rayon::current_num_threads() >= 2 {
        assert!(merged.len() >= 4, "{merged:?}");
    }
}
