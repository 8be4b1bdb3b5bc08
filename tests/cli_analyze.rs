//! `spinedose analyze` as scripts use it: the real binary, real files, exit codes and the one-line errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "support/wav.rs"]
mod wav;
use wav::pcm16_wav;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("core/tests/fixtures")
        .join(name)
}

fn analyze(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .arg("analyze")
        .args(args)
        .output()
        .expect("the spinedose binary runs")
}

fn report(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON report")
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn every_example_layout_gives_a_report_with_its_rate() {
    let cases = [
        ("seatpad_generic_1000Hz_ms2.csv", 1000.0, vec![]),
        ("mems_logger_400Hz_g_iso8601.csv", 400.0, vec![]),
        ("shimmer_style_900Hz_unixms.csv", 900.0, vec![]),
        ("eu_locale_512Hz_semicolon_decimal_comma.csv", 512.0, vec![]),
        (
            "hvm200_style_raw_7161Hz_f32le_xyz.bin",
            7161.45833,
            vec!["--sample-rate", "7161.45833"],
        ),
    ];
    for (file, rate, extra) in cases {
        let path = fixture(file).display().to_string();
        let mut args = vec![path.as_str()];
        args.extend(extra);
        let r = report(&analyze(&args));
        let fs = r["input"]["sample_rate_hz"].as_f64().unwrap();
        assert!((fs - rate).abs() / rate < 1e-3, "{file}: {fs}");
        for section in ["iso2631_1", "iso2631_5", "spine", "irf"] {
            assert!(r[section].is_object(), "{file}: {section} missing");
        }
        assert_eq!(r["iso2631_5"]["edition"], "2004");
        assert_eq!(r["exposure"]["age_years"], 65.0);
    }
}

#[test]
fn bad_input_exits_2_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let head = "time_s,ax_m_s2,ay_m_s2,az_m_s2\n0.000,0,0,0\n0.001,0,0,0\n";
    let cases = [
        (
            "truncated.csv",
            format!("{head}0.002,0,0\n0.003,0,0,0\n"),
            "line 4",
        ),
        (
            "text.csv",
            format!("{head}0.002,0,abc,0\n0.003,0,0,0\n"),
            "line 4",
        ),
        (
            "nan.csv",
            format!("{head}0.002,0,0,NaN\n0.003,0,0,0\n"),
            "line 4",
        ),
        (
            "duplicate.csv",
            format!("{head}0.001,0,0,0\n0.002,0,0,0\n"),
            "line 4",
        ),
        ("empty.csv", String::new(), "empty"),
    ];
    for (name, text, expect) in cases {
        let path = write(dir.path(), name, &text);
        let out = analyze(&[&path]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            out.stdout.is_empty(),
            "{name}: a failed run prints no report"
        );
        assert!(err.contains(expect) && err.contains(name), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: one line: {err}");
    }
}

#[test]
fn bad_options_exit_2_naming_the_option() {
    let path = fixture("seatpad_generic_1000Hz_ms2.csv")
        .display()
        .to_string();
    let out = analyze(&[&path, "--exposure-years", "45.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("exposure-years"));
    let out = analyze(&[&path, "--age-start", "60", "--exposure-years", "40"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "S_u − c ≤ 0 at the end of exposure is refused"
    );
    let out = analyze(&[&path, "--body-mass-kg", "75.0", "--days-per-year", "240.0"]);
    assert!(out.status.success(), "240.0 is accepted like 240");
}

#[test]
fn help_documents_every_option_with_its_default() {
    let out = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(["analyze", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--format",
        "--units",
        "--sample-rate",
        "--gravity-removal",
        "--daily-exposure-h",
        "--days-per-year",
        "--age-start",
        "--exposure-years",
        "--age",
        "--body-mass-kg",
        "--series",
    ] {
        assert!(help.contains(flag), "--help lacks {flag}");
    }
    assert!(
        help.contains("[default: 8]")
            && help.contains("[default: 240]")
            && help.contains("[default: 75]")
    );
}

#[test]
fn series_has_the_documented_columns_and_one_row_per_sample() {
    let dir = tempfile::tempdir().unwrap();
    let out_csv = dir.path().join("series.csv");
    let path = fixture("seatpad_generic_1000Hz_ms2.csv")
        .display()
        .to_string();
    let r = report(&analyze(&[&path, "--series", out_csv.to_str().unwrap()]));
    let text = std::fs::read_to_string(&out_csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "t_s,seat_z_ms2,pelvis_z_ms2,lower_torso_z_ms2,upper_torso_z_ms2,head_neck_z_ms2,seat_force_n,l5s1_force_n"
        )
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, r["input"]["samples"].as_u64().unwrap());
    // The series and the report come from one simulation: the report's L5/S1 maximum is the column's.
    let max_l5s1 = rows.iter().map(|row| row[7]).fold(f64::MIN, f64::max);
    let reported = r["spine"]["l5s1_force_n"]["max"].as_f64().unwrap();
    assert!(
        (max_l5s1 - reported).abs() / reported < 1e-5,
        "{max_l5s1} vs {reported}"
    );
}

/// `--flag <a|b|c>` pairs in a text (the `--help` output or the README's synopsis `[--flag a|b|c]`).
fn enumerated_options(
    text: &str,
    open: Option<char>,
    close: Option<char>,
) -> Vec<(String, Vec<String>)> {
    let mut found = Vec::new();
    for (i, _) in text.match_indices("--") {
        let rest = &text[i + 2..];
        let flag: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
            .collect();
        let after = rest[flag.len()..].trim_start_matches(' ');
        let after = match open {
            Some(open) => match after.strip_prefix(open) {
                Some(a) => a,
                None => continue,
            },
            None => after,
        };
        let value: String = after
            .chars()
            .take_while(|&c| Some(c) != close && !c.is_whitespace() && c != ']')
            .collect();
        if value.contains('|') && flag.starts_with(|c: char| c.is_ascii_lowercase()) {
            found.push((flag, value.split('|').map(str::to_owned).collect()));
        }
    }
    found.sort();
    found.dedup();
    found
}

#[test]
fn every_documented_value_of_every_enumerated_option_is_accepted() {
    let help = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(["analyze", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    let from_help = enumerated_options(&help, Some('<'), Some('>'));
    let names: Vec<&str> = from_help.iter().map(|(f, _)| f.as_str()).collect();
    for expected in [
        "format",
        "units",
        "gravity-removal",
        "integrator",
        "seat-contact",
        "mass-scaling",
        "limits",
    ] {
        assert!(
            names.contains(&expected),
            "--{expected} missing from --help: {names:?}"
        );
    }

    // The README's synopses (analyze and serve) offer exactly the spellings `--help` does.
    let serve_help = Command::new(env!("CARGO_BIN_EXE_spinedose"))
        .args(["serve", "--help"])
        .output()
        .unwrap();
    let from_serve_help = enumerated_options(
        &String::from_utf8(serve_help.stdout).unwrap(),
        Some('<'),
        Some('>'),
    );
    assert!(
        from_serve_help.iter().any(|(f, _)| f == "role"),
        "--role missing from serve --help: {from_serve_help:?}"
    );
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let from_readme = enumerated_options(&readme, None, None);
    assert!(
        from_readme.len() >= 8,
        "the README's synopses: {from_readme:?}"
    );
    for (flag, values) in &from_readme {
        let help_values = from_help
            .iter()
            .chain(&from_serve_help)
            .find(|(f, _)| f == flag)
            .map(|(_, v)| v);
        assert_eq!(
            help_values,
            Some(values),
            "README --{flag} {values:?} vs --help"
        );
    }

    let json = fixture("seatpad_generic_1000Hz_ms2.csv");
    let raw = fixture("hvm200_style_raw_7161Hz_f32le_xyz.bin");
    for (flag, values) in &from_help {
        for value in values {
            let out = match (flag.as_str(), value.as_str()) {
                ("format", "raw-f32le") => analyze(&[
                    raw.to_str().unwrap(),
                    "--format",
                    value,
                    "--sample-rate",
                    "7161.458",
                ]),
                ("format", "wav") => {
                    let dir = tempfile::tempdir().unwrap();
                    let p = dir.path().join("r.dat");
                    std::fs::write(
                        &p,
                        pcm16_wav(200, &[[1, 2, 3], [3, 2, 1], [0, 0, 0], [-1, -2, -3]]),
                    )
                    .unwrap();
                    analyze(&[
                        p.to_str().unwrap(),
                        "--format",
                        value,
                        "--scale-ms2-per-unit",
                        "0.01",
                    ])
                }
                ("format", "json") => {
                    let dir = tempfile::tempdir().unwrap();
                    let p = write(
                        dir.path(),
                        "r.txt",
                        r#"{"sample_rate_hz": 200, "units": "m/s2", "x": [0,1,0,1], "y": [0,0,1,1], "z": [1,0,0,1]}"#,
                    );
                    analyze(&[&p, "--format", value])
                }
                // The seatpad file's header says m/s²: other units would contradict it.
                ("units", _) => {
                    let dir = tempfile::tempdir().unwrap();
                    let p = write(
                        dir.path(),
                        "r.csv",
                        "x,y,z\n0,0,1\n0.1,0,1\n0,0.1,1\n0,0,1.1\n",
                    );
                    analyze(&[&p, "--units", value, "--sample-rate", "200"])
                }
                _ => analyze(&[json.to_str().unwrap(), &format!("--{flag}"), value]),
            };
            assert!(
                out.status.success(),
                "--{flag} {value}: exit {:?}: {}",
                out.status.code(),
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
}

#[test]
fn a_pcm_wav_is_analysed_with_its_header_rate_and_scale() {
    let rate = 500u32;
    // 4 s; z = 1 m/s² at 4 Hz in counts of 1e-3 m/s², x and y at half and a fifth of it.
    let frames: Vec<[i16; 3]> = (0..4 * rate)
        .map(|i| {
            let s = (2.0 * std::f64::consts::PI * 4.0 * f64::from(i) / f64::from(rate)).sin();
            [(500.0 * s) as i16, (200.0 * s) as i16, (1000.0 * s) as i16]
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.wav");
    std::fs::write(&path, pcm16_wav(rate, &frames)).unwrap();
    let p = path.to_str().unwrap();

    let r = report(&analyze(&[p, "--scale-ms2-per-unit", "0.001"]));
    assert_eq!(r["input"]["sample_rate_hz"].as_f64(), Some(f64::from(rate)));
    assert_eq!(r["input"]["samples"].as_u64(), Some(u64::from(4 * rate)));
    // Per-channel scales: the same z, x and y doubled; the spine sees z only, so its peak matches.
    let per = report(&analyze(&[p, "--scale-ms2-per-unit", "0.002,0.002,0.001"]));
    assert_eq!(
        per["spine"]["l5s1_force_n"]["max"],
        r["spine"]["l5s1_force_n"]["max"]
    );

    // Without a scale: exit 2 naming the option.
    let out = analyze(&[p]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("scale_ms2_per_unit") && err.contains("x.wav"),
        "{err}"
    );
    // A scale list that fits neither one value nor the three channels.
    let out = analyze(&[p, "--scale-ms2-per-unit", "0.001,0.001"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        analyze(&[p, "--format", "wav", "--scale-ms2-per-unit", "0.001"])
            .status
            .success()
    );

    // The same samples with the channels stored z, x, y: `--channels` reads the same report.
    let turned: Vec<[i16; 3]> = frames.iter().map(|f| [f[2], f[0], f[1]]).collect();
    let path = dir.path().join("zxy.wav");
    std::fs::write(&path, pcm16_wav(rate, &turned)).unwrap();
    let q = path.to_str().unwrap();
    let same = report(&analyze(&[
        q,
        "--scale-ms2-per-unit",
        "0.001",
        "--channels",
        "z,x,y",
    ]));
    assert_eq!(same, r);
    // Read as stored (x, y, z = channels 1–3) the axes differ: the option is what made them equal.
    let plain = report(&analyze(&[q, "--scale-ms2-per-unit", "0.001"]));
    assert_ne!(plain["iso2631_1"], r["iso2631_1"]);
    // A list that does not parse is a usage error naming the option.
    let out = analyze(&[q, "--scale-ms2-per-unit", "0.001", "--channels", "z,x"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--channels") && err.contains("y"), "{err}");
}

#[test]
fn units_that_contradict_the_file_exit_2_naming_where_unless_overridden() {
    // The MEMS example: `# …; units=g; …` on line 1, the header `timestamp,x_g,y_g,z_g` on line 2.
    let mems = fixture("mems_logger_400Hz_g_iso8601.csv")
        .display()
        .to_string();
    let out = analyze(&[&mems, "--units", "m/s2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.lines().count() == 1
            && err.contains("line 2, column 2 (x_g)")
            && err.contains("units conflict")
            && err.contains("--units-override"),
        "{err}"
    );
    let as_file = report(&analyze(&[&mems]));
    let forced = report(&analyze(&[&mems, "--units", "m/s2", "--units-override"]));
    let warned = forced["input"]["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w["code"] == "units_overridden");
    assert!(warned, "{}", forced["input"]["warnings"]);
    // Read as m/s², every acceleration is the file's reading divided by g: a_w scales exactly (linear
    // filters), to the f32 rounding of the samples.
    let a_w = |r: &serde_json::Value| r["iso2631_1"]["axes"]["z"]["a_w_ms2"].as_f64().unwrap();
    let ratio = a_w(&as_file) / a_w(&forced);
    assert!((ratio - 9.80665).abs() < 1e-4, "{ratio}");
}

/// The README and `docs/*.md` hold up: every relative Markdown link `](path)` or `](path#anchor)` names a
/// file that exists beside the document (and, into a Markdown file, a heading it has, by GitHub's anchor
/// rule), and every `--flag` written in code (a fenced block or a backtick span) after `spinedose <command>`
/// is one that command's `--help` lists. Web links, `mailto:` and links within the same page are not checked;
/// other programs' flags (curl, cargo, wrk, …) are not read, as a command starts at the word `spinedose`. In a
/// fenced block a command runs on over lines ending in `\` and over lines indented deeper than its first one;
/// it ends at `;`, `&&`, `||`, a `#` comment or a pipe into another program.
#[test]
fn every_relative_link_and_documented_flag_exists() {
    use std::collections::{BTreeSet, HashMap};

    /// A command word or a flag's name: `[a-z][a-z0-9-]*`.
    fn is_word(s: &str) -> bool {
        s.starts_with(|c: char| c.is_ascii_lowercase())
            && s.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    }

    /// Every `--flag` in a piece of text, where `--` does not continue a word.
    fn flags_in(text: &str) -> Vec<String> {
        let mut found = Vec::new();
        for (i, _) in text.match_indices("--") {
            if text[..i]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '-')
            {
                continue;
            }
            let name: String = text[i + 2..]
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '-')
                .collect();
            if is_word(&name) {
                found.push(format!("--{name}"));
            }
        }
        found
    }

    /// The fenced blocks, the backtick spans (each paragraph's, joined into one line) and the text outside
    /// the fenced blocks.
    fn split_markdown(text: &str) -> (Vec<String>, Vec<String>, String) {
        fn spans(paragraph: &str, out: &mut Vec<String>) {
            let parts: Vec<&str> = paragraph.split('`').collect();
            for (i, part) in parts.iter().enumerate() {
                if i % 2 == 1 && i + 1 < parts.len() {
                    out.push(part.replace('\n', " "));
                }
            }
        }
        let (mut blocks, mut inline, mut prose) = (Vec::new(), Vec::new(), String::new());
        let mut block: Option<String> = None;
        let mut paragraph = String::new();
        for line in text.lines() {
            if line.trim_start().starts_with("```") {
                match block.take() {
                    Some(b) => blocks.push(b),
                    None => {
                        spans(&paragraph, &mut inline);
                        paragraph.clear();
                        block = Some(String::new());
                    }
                }
                continue;
            }
            if let Some(b) = block.as_mut() {
                b.push_str(line);
                b.push('\n');
                continue;
            }
            prose.push_str(line);
            prose.push('\n');
            if line.trim().is_empty() {
                spans(&paragraph, &mut inline);
                paragraph.clear();
            } else {
                paragraph.push_str(line);
                paragraph.push('\n');
            }
        }
        spans(&paragraph, &mut inline);
        (blocks, inline, prose)
    }

    /// A fenced block's commands as single lines: continued over `\` and over deeper-indented lines.
    fn block_commands(block: &str) -> Vec<String> {
        let indent = |l: &str| l.len() - l.trim_start().len();
        let lines: Vec<&str> = block.lines().collect();
        let mut commands = Vec::new();
        let mut i = 0;
        while i < lines.len() {
            let first = i;
            let mut command = lines[i].trim_end().to_string();
            while i + 1 < lines.len()
                && (lines[i].trim_end().ends_with('\\')
                    || (!lines[i + 1].trim().is_empty()
                        && indent(lines[i + 1]) > indent(lines[first])))
            {
                i += 1;
                command = format!("{} {}", command.trim_end_matches('\\'), lines[i].trim());
            }
            commands.push(command);
            i += 1;
        }
        commands
    }

    /// GitHub's anchors of a Markdown file's headings: lower case, spaces to `-`, other punctuation dropped,
    /// `-1`, `-2`, … after repeats.
    fn anchors(text: &str) -> BTreeSet<String> {
        let (_, _, prose) = split_markdown(text);
        let mut seen: HashMap<String, usize> = HashMap::new();
        let mut out = BTreeSet::new();
        for line in prose.lines() {
            let hashes = line.chars().take_while(|&c| c == '#').count();
            if hashes == 0 || hashes > 6 || !line[hashes..].starts_with(' ') {
                continue;
            }
            let slug: String = line[hashes..]
                .trim()
                .trim_end_matches('#')
                .trim()
                .to_lowercase()
                .chars()
                .filter_map(|c| match c {
                    ' ' => Some('-'),
                    c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                    _ => None,
                })
                .collect();
            let n = seen.entry(slug.clone()).or_insert(0);
            out.insert(if *n == 0 {
                slug.clone()
            } else {
                format!("{slug}-{n}")
            });
            *n += 1;
        }
        out
    }

    /// A command's help: its option lines' flags and its subcommands, or `None` when it is no command.
    type Help = Option<(BTreeSet<String>, BTreeSet<String>)>;
    fn help(path: &[String]) -> Help {
        let out = Command::new(env!("CARGO_BIN_EXE_spinedose"))
            .args(path)
            .arg("--help")
            .output()
            .expect("the spinedose binary runs");
        if !out.status.success() {
            return None;
        }
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        let mut flags = BTreeSet::new();
        let mut commands = BTreeSet::new();
        let mut in_commands = false;
        for line in text.lines() {
            // A section starts at a line that is not indented (`Commands:`, `Options:`).
            if !line.starts_with(' ') {
                in_commands = line.starts_with("Commands:");
            } else if in_commands && !line.starts_with("   ") {
                commands.extend(line.split_whitespace().next().map(str::to_string));
            }
            // Option lines: `  -h, --help`, `      --units <m/s2|g|mg>`.
            let option = line.trim_start();
            let option = match option.as_bytes() {
                [b'-', c, b',', b' ', ..] if *c != b'-' => &option[4..],
                _ => option,
            };
            if option.starts_with("--") {
                flags.extend(flags_in(option).into_iter().take(1));
            }
        }
        Some((flags, commands))
    }

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/ exists")
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    assert!(!docs.is_empty(), "no docs/*.md");
    files.extend(docs);

    let mut helps: HashMap<Vec<String>, Help> = HashMap::new();
    let mut help_of = |path: &[String]| -> Help {
        helps
            .entry(path.to_vec())
            .or_insert_with(|| help(path))
            .clone()
    };
    let no_command: &[String] = &[];
    let top = help_of(no_command).expect("spinedose --help").1;
    assert!(top.contains("analyze") && top.contains("serve"), "{top:?}");

    let is_spinedose = |word: &str| word == "spinedose" || word.ends_with("/spinedose");
    let mut problems = Vec::new();
    let (mut links, mut commands) = (0, 0);
    for file in &files {
        let name = file.strip_prefix(root).unwrap().display().to_string();
        let text = std::fs::read_to_string(file).unwrap();
        let (blocks, inline, prose) = split_markdown(&text);

        // (a) Relative links.
        for (i, _) in prose.match_indices("](") {
            let rest = &prose[i + 2..];
            let target = rest[..rest.find(')').unwrap_or(rest.len())]
                .split_whitespace()
                .next()
                .unwrap_or("");
            if target.is_empty()
                || target.starts_with('#')
                || ["http://", "https://", "mailto:"]
                    .iter()
                    .any(|p| target.starts_with(p))
            {
                continue;
            }
            links += 1;
            let (path, anchor) = match target.split_once('#') {
                Some((path, anchor)) => (path, Some(anchor)),
                None => (target, None),
            };
            let resolved = file.parent().unwrap().join(path);
            if !resolved.exists() {
                problems.push(format!("{name}: link ({target}): {path} does not exist"));
                continue;
            }
            if let (Some(anchor), true) = (anchor, path.ends_with(".md")) {
                let there = anchors(&std::fs::read_to_string(&resolved).unwrap());
                if !there.contains(anchor) {
                    problems.push(format!(
                        "{name}: link ({target}): no heading #{anchor} in {path} (it has {there:?})"
                    ));
                }
            }
        }

        // (b) Flags after `spinedose <command>`.
        let lines = blocks
            .iter()
            .map(String::as_str)
            .flat_map(block_commands)
            .chain(inline);
        for line in lines {
            let tokens: Vec<&str> = line.split_whitespace().collect();
            let mut t = 0;
            while t < tokens.len() {
                let word = tokens[t];
                t += 1;
                if !is_spinedose(word) {
                    continue;
                }
                // The command path: `analyze`, `keys create`, `store copy`, `tenants set-limits`.
                let mut path: Vec<String> = Vec::new();
                match tokens.get(t) {
                    Some(sub) if is_word(sub) => {
                        if !top.contains(*sub) {
                            problems
                                .push(format!("{name}: `{line}`: no command `spinedose {sub}`"));
                            continue;
                        }
                        path.push(sub.to_string());
                        t += 1;
                    }
                    _ => continue,
                }
                let (mut known, subcommands) = help_of(&path).expect("a listed command has help");
                if let Some(subsub) = tokens.get(t).filter(|s| subcommands.contains(**s)) {
                    path.push(subsub.to_string());
                    t += 1;
                    known.extend(help_of(&path).expect("a listed subcommand has help").0);
                }
                commands += 1;
                // Its words up to the end of the command.
                while t < tokens.len() {
                    let token = tokens[t];
                    let pipe_to_program = token == "|"
                        && tokens.get(t + 1).is_some_and(|next| !next.starts_with('-'));
                    if pipe_to_program
                        || [";", "&&", "||"].contains(&token)
                        || token.starts_with('#')
                        || is_spinedose(token)
                    {
                        break;
                    }
                    for flag in flags_in(token) {
                        if !known.contains(&flag) {
                            problems.push(format!(
                                "{name}: `{line}`: `spinedose {}` has no {flag} (--help lists {known:?})",
                                path.join(" ")
                            ));
                        }
                    }
                    let ends = token.ends_with(';');
                    t += 1;
                    if ends {
                        break;
                    }
                }
            }
        }
    }
    assert!(
        links > 0 && commands > 0,
        "{links} links, {commands} commands"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
