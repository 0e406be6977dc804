//! The import mapping (formats.md "Import mapping") as a round trip: the first three cycles of
//! the shared `paper_example` drive are rewritten by this test in another layout (column order,
//! header names or none, skipped lines, delimiter, decimal comma), another length and angle unit,
//! another time format and zone, and another sensor axis convention; read back through the
//! matching mapping, the results and residuals must equal those of the default file byte for
//! byte after the time column, and the time column must be the ISO text formats.md prescribes.
//!
//! The unit conversions of the writer are exact decimal arithmetic done here (long division on
//! integers), independent of the reader's.
// Host only (proptest is a host dev-dependency; `wasm-pack test` builds every test target).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use proptest::prelude::*;
use shieldpose::pipeline::{Output, Pipeline};

fn paper(file: &str) -> String {
    let p = common::shared().join("drives/paper_example").join(file);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Data rows (without header and comments) of the first three cycles.
fn ts_rows() -> Vec<Vec<String>> {
    rows(&paper("ts.csv"), 9)
}

fn incl_rows() -> Vec<Vec<String>> {
    rows(&paper("incl.csv"), 739)
}

fn rows(text: &str, n: usize) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .take(n)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

fn run(project: &str, ts: &str, incl: &str) -> Output {
    let mut p = Pipeline::from_project_json(project, "ts.csv", "incl.csv").expect("project");
    p.push_total_station(ts.as_bytes()).expect("ts");
    p.end_total_station().expect("end ts");
    p.push_inclinometer(incl.as_bytes()).expect("incl");
    p.finish().expect("finish")
}

fn base_project() -> serde_json::Value {
    serde_json::from_str(&paper("project.json")).expect("project json")
}

fn default_output() -> Output {
    let join = |r: Vec<Vec<String>>, h: &str| {
        let mut s = format!("{h}\n");
        for row in r {
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    };
    run(
        &paper("project.json"),
        &join(ts_rows(), "time,point,x,y,z"),
        &join(incl_rows(), "time,pitch,roll"),
    )
}

// ---- exact decimal arithmetic of the writer ----

/// `(negative, mantissa, exponent)` of a plain decimal text.
fn parts(s: &str) -> (bool, u128, i32) {
    let neg = s.starts_with('-');
    let t = s.trim_start_matches(['-', '+']);
    let (int, frac) = t.split_once('.').unwrap_or((t, ""));
    let m: u128 = format!("{int}{frac}").parse().expect("digits");
    (neg, m, -(frac.len() as i32))
}

/// `value · num / den` as a decimal text with 30 fraction digits beyond the value's own
/// (exact when it terminates, else far below the f64 resolution).
fn times(s: &str, num: u128, den: u128) -> String {
    let (neg, m, e) = parts(s);
    let n = m * num;
    let (q, mut r) = (n / den, n % den);
    let mut digits = q.to_string();
    let mut frac = String::new();
    for _ in 0..30 {
        r *= 10;
        frac.push((b'0' + (r / den) as u8) as char);
        r %= den;
    }
    // Apply the exponent e (<= 0) by moving the decimal point.
    let shift = (-e) as usize;
    while digits.len() <= shift {
        digits.insert(0, '0');
    }
    let (ip, fp) = digits.split_at(digits.len() - shift);
    format!("{}{ip}.{fp}{frac}", if neg { "-" } else { "" })
}

/// Degrees as packed `d.mmss` + decimals of seconds (exact: the values have 6 decimals).
fn to_dms(s: &str) -> String {
    let (neg, m, e) = parts(s);
    // total seconds · 10^-e
    let scale = 10u128.pow((-e) as u32);
    let total = m * 3600;
    let (d, rem) = (total / (3600 * scale), total % (3600 * scale));
    let (mi, sec) = (rem / (60 * scale), rem % (60 * scale));
    let (si, sf) = (sec / scale, sec % scale);
    format!(
        "{}{d}.{mi:02}{si:02}{:0width$}",
        if neg { "-" } else { "" },
        sf,
        width = (-e) as usize
    )
}

fn negate(s: &str) -> String {
    match s.strip_prefix('-') {
        Some(t) => t.to_string(),
        None => format!("-{s}"),
    }
}

// ---- times ----

/// `2025-09-16T07:45:18.85Z` → (y, mo, d, h, mi, s, frac text).
fn civil(t: &str) -> (i64, i64, i64, i64, i64, i64, String) {
    let n = |r: std::ops::Range<usize>| t[r].parse::<i64>().unwrap();
    let frac = t[19..]
        .trim_end_matches('Z')
        .trim_start_matches('.')
        .to_string();
    (
        n(0..4),
        n(5..7),
        n(8..10),
        n(11..13),
        n(14..16),
        n(17..19),
        frac,
    )
}

#[derive(Debug, Clone, Copy)]
enum TimeStyle {
    Auto,
    /// `%d.%m.%Y %H:%M:%S%.f` in +01:00.
    Pattern,
    /// Date and time-of-day columns joined.
    Joined,
    UnixS,
    UnixMs,
    /// `%H:%M:%S%.f` with `time.date`.
    TimeOfDay,
}

/// The written field(s) of one time, and the ISO text expected in the results.
fn write_time(t: &str, style: TimeStyle) -> (Vec<String>, String) {
    let (y, mo, d, h, mi, s, frac) = civil(t);
    let dot = if frac.is_empty() {
        String::new()
    } else {
        format!(".{frac}")
    };
    let unix = {
        // days from civil (independent: count days per year and month)
        let mut days = 0i64;
        for yy in 1970..y {
            days += if (yy % 4 == 0 && yy % 100 != 0) || yy % 400 == 0 {
                366
            } else {
                365
            };
        }
        let ml = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31];
        for (k, len) in ml.iter().enumerate().take((mo - 1) as usize) {
            days += len + i64::from(k == 1 && y % 4 == 0);
        }
        (days + d - 1) * 86_400 + h * 3600 + mi * 60 + s
    };
    let z = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}{dot}Z");
    match style {
        TimeStyle::Auto => (vec![t.to_string()], t.to_string()),
        TimeStyle::Pattern => (
            vec![format!("{d}.{mo:02}.{y} {}:{mi:02}:{s:02}{dot}", h + 1)],
            format!(
                "{y:04}-{mo:02}-{d:02}T{:02}:{mi:02}:{s:02}{dot}+01:00",
                h + 1
            ),
        ),
        TimeStyle::Joined => (
            vec![
                format!("{d:02}.{mo:02}.{y}"),
                format!("{}:{mi:02}:{s:02}{dot}", h + 1),
            ],
            format!(
                "{y:04}-{mo:02}-{d:02}T{:02}:{mi:02}:{s:02}{dot}+01:00",
                h + 1
            ),
        ),
        TimeStyle::UnixS => (vec![format!("{unix}{dot}")], z),
        TimeStyle::UnixMs => {
            let ms = format!("{frac:0<3}");
            (
                vec![format!("{unix}{ms}")],
                format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ms}Z"),
            )
        }
        TimeStyle::TimeOfDay => (vec![format!("{h:02}:{mi:02}:{s:02}{dot}")], z),
    }
}

fn time_json(style: TimeStyle) -> serde_json::Value {
    use serde_json::json;
    match style {
        TimeStyle::Auto => json!({}),
        TimeStyle::Pattern | TimeStyle::Joined => {
            json!({"format": "%d.%m.%Y %H:%M:%S%.f", "zone": "+01:00"})
        }
        TimeStyle::UnixS => json!({"format": "unix_s"}),
        TimeStyle::UnixMs => json!({"format": "unix_ms"}),
        TimeStyle::TimeOfDay => json!({"format": "%H:%M:%S%.f", "date": "2025-09-16"}),
    }
}

// ---- layouts ----

#[derive(Debug, Clone)]
struct Layout {
    delimiter: &'static str,
    decimal_comma: bool,
    header: bool,
    skip_lines: usize,
    /// Output column k holds input role `order[k]`.
    order: Vec<usize>,
    names: bool,
}

const TS_NAMES: [[&str; 6]; 2] = [
    ["Date", "Time", "Pt ID", "Northing", "Easting", "Elevation"],
    ["日期", "时间", "点号", "X", "Y", "高程"],
];

/// Writes rows: `cells[r][role]` is a list of fields (time may be two).
fn write_log(cells: &[Vec<Vec<String>>], names: &[Vec<String>], l: &Layout) -> String {
    let d = match l.delimiter {
        "whitespace" => "  ",
        d => d,
    };
    let mut s = String::new();
    for k in 0..l.skip_lines {
        s.push_str(&format!("exported by a test, junk line {k}\n"));
    }
    let fix = |v: &str| {
        if l.decimal_comma {
            v.replace('.', ",")
        } else {
            v.to_string()
        }
    };
    if l.header {
        let h: Vec<String> = l.order.iter().flat_map(|&r| names[r].clone()).collect();
        s.push_str(&h.join(d));
        s.push('\n');
    }
    for row in cells {
        let f: Vec<String> = l
            .order
            .iter()
            .flat_map(|&r| {
                row[r]
                    .iter()
                    .map(move |v| if r == 0 { v.clone() } else { fix(v) })
            })
            .collect();
        s.push_str(&f.join(d));
        s.push_str(if l.delimiter == "whitespace" {
            " \r\n"
        } else {
            "\n"
        });
    }
    s
}

/// The mapping of `columns`: role → header name(s) or 1-based number(s).
fn columns_json(roles: &[&str], names: &[Vec<String>], l: &Layout) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    let mut col = 1u64;
    for &r in &l.order {
        let width = names[r].len() as u64;
        let v: Vec<serde_json::Value> = (0..width)
            .map(|k| {
                if l.header && l.names {
                    serde_json::json!(names[r][k as usize])
                } else {
                    serde_json::json!(col + k)
                }
            })
            .collect();
        col += width;
        m.insert(
            roles[r].to_string(),
            if v.len() == 1 {
                v[0].clone()
            } else {
                serde_json::Value::Array(v)
            },
        );
    }
    serde_json::Value::Object(m)
}

fn layout_json(l: &Layout) -> serde_json::Value {
    serde_json::json!({
        "header": l.header,
        "skip_lines": l.skip_lines,
        "delimiter": l.delimiter,
        "decimal": if l.decimal_comma { "," } else { "." },
    })
}

#[derive(Debug, Clone)]
struct Case {
    ts_layout: Layout,
    incl_layout: Layout,
    ts_time: TimeStyle,
    incl_time: TimeStyle,
    /// (unit name, factor num/den with value_in_unit = value · den/num)
    length: (&'static str, u128, u128),
    angle: &'static str,
    swap: bool,
    pitch_sign: i8,
    roll_sign: i8,
    ts_names: usize,
}

fn check(case: &Case) {
    let want = default_output();
    let l = &case.ts_layout;
    // Total station: roles time, point, x, y, z.
    let mut ts_cells = Vec::new();
    let mut expected_times = Vec::new();
    for r in ts_rows() {
        let (t, iso) = write_time(&r[0], case.ts_time);
        expected_times.push(iso);
        let len = |v: &str| {
            let (_, num, den) = case.length;
            if num == den {
                v.to_string()
            } else {
                times(v, den, num)
            }
        };
        ts_cells.push(vec![
            t,
            vec![r[1].clone()],
            vec![len(&r[2])],
            vec![len(&r[3])],
            vec![len(&r[4])],
        ]);
    }
    let joined = matches!(case.ts_time, TimeStyle::Joined);
    let n = &TS_NAMES[case.ts_names];
    let ts_names: Vec<Vec<String>> = vec![
        if joined {
            vec![n[0].to_string(), n[1].to_string()]
        } else {
            vec![n[1].to_string()]
        },
        vec![n[2].to_string()],
        vec![n[3].to_string()],
        vec![n[4].to_string()],
        vec![n[5].to_string()],
    ];
    // Names with a space cannot be whitespace-delimited header fields.
    let ts_names: Vec<Vec<String>> = ts_names
        .into_iter()
        .map(|v| {
            v.into_iter()
                .map(|n| {
                    if l.delimiter == "whitespace" {
                        n.replace(' ', "_")
                    } else {
                        n
                    }
                })
                .collect()
        })
        .collect();
    let ts_text = write_log(&ts_cells, &ts_names, l);
    // Inclinometer: roles time, X, Y (sensor axes).
    let mut incl_cells = Vec::new();
    for r in incl_rows() {
        let (t, _) = write_time(&r[0], case.incl_time);
        let signed = |v: &str, s: i8| if s < 0 { negate(v) } else { v.to_string() };
        let (x, y) = if case.swap {
            (
                signed(&r[2], case.roll_sign),
                signed(&r[1], case.pitch_sign),
            )
        } else {
            (
                signed(&r[1], case.pitch_sign),
                signed(&r[2], case.roll_sign),
            )
        };
        let unit = |v: &str| match case.angle {
            "deg" => v.to_string(),
            "gon" => times(v, 10, 9),
            "dms" => to_dms(v),
            other => unreachable!("{other}"),
        };
        incl_cells.push(vec![t, vec![unit(&x)], vec![unit(&y)]]);
    }
    let ij = matches!(case.incl_time, TimeStyle::Joined);
    let incl_names: Vec<Vec<String>> = vec![
        if ij {
            vec!["Datum".into(), "Uhrzeit".into()]
        } else {
            vec!["Zeit".into()]
        },
        vec!["X-Tilt".into()],
        vec!["Y-Tilt".into()],
    ];
    let incl_text = write_log(&incl_cells, &incl_names, &case.incl_layout);
    let mut ts_map = layout_json(l);
    ts_map["columns"] = columns_json(&["time", "point", "x", "y", "z"], &ts_names, l);
    ts_map["length_unit"] = serde_json::json!(case.length.0);
    ts_map["time"] = time_json(case.ts_time);
    let mut incl_map = layout_json(&case.incl_layout);
    incl_map["columns"] = columns_json(&["time", "pitch", "roll"], &incl_names, &case.incl_layout);
    incl_map["angle_unit"] = serde_json::json!(case.angle);
    incl_map["time"] = time_json(case.incl_time);
    incl_map["swap_axes"] = serde_json::json!(case.swap);
    incl_map["pitch_sign"] = serde_json::json!(case.pitch_sign);
    incl_map["roll_sign"] = serde_json::json!(case.roll_sign);
    let mut project = base_project();
    project["import"] = serde_json::json!({"total_station": ts_map, "inclinometer": incl_map});
    let got = run(&project.to_string(), &ts_text, &incl_text);
    assert_eq!(
        got.total_station.rejected, 0,
        "{:?}",
        got.total_station.rejections
    );
    assert_eq!(
        got.inclinometer.rejected,
        0,
        "{:?}",
        got.inclinometer.rejections.first()
    );
    let strip_time = |csv: &str| -> Vec<String> {
        csv.lines()
            .map(|l| {
                let mut f: Vec<&str> = l.split(',').collect();
                f.remove(1);
                f.join(",")
            })
            .collect()
    };
    assert_eq!(
        strip_time(&got.results_csv()),
        strip_time(&want.results_csv())
    );
    assert_eq!(got.residuals_csv(), want.residuals_csv());
    // The reference time of a cycle is its last row's: rows 3, 6 and 9.
    let times: Vec<String> = got
        .results_csv()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().to_string())
        .collect();
    assert_eq!(
        times,
        [2, 5, 8].map(|k| expected_times[k].clone()),
        "time column"
    );
    let (a, b) = (&got.inclinometer, &want.inclinometer);
    assert_eq!(
        (a.rows_read, a.accepted, a.outside_any_cycle),
        (b.rows_read, b.accepted, b.outside_any_cycle)
    );
}

fn layout(width: usize) -> impl Strategy<Value = Layout> {
    (
        prop::sample::select(vec![",", ";", "\t", "whitespace"]),
        any::<bool>(),
        any::<bool>(),
        0usize..3,
        Just((0..width).collect::<Vec<usize>>()).prop_shuffle(),
        any::<bool>(),
    )
        .prop_map(
            |(delimiter, comma, header, skip_lines, order, names)| Layout {
                delimiter,
                decimal_comma: comma && delimiter != ",",
                header,
                skip_lines,
                order,
                names,
            },
        )
}

fn time_style() -> impl Strategy<Value = TimeStyle> {
    prop::sample::select(vec![
        TimeStyle::Auto,
        TimeStyle::Pattern,
        TimeStyle::Joined,
        TimeStyle::UnixS,
        TimeStyle::UnixMs,
        TimeStyle::TimeOfDay,
    ])
}

fn case() -> impl Strategy<Value = Case> {
    (
        layout(5),
        layout(3),
        time_style(),
        time_style(),
        prop::sample::select(vec![
            ("m", 1u128, 1u128),
            ("mm", 1, 1000),
            ("ft", 3048, 10_000),
            ("usft", 1200, 3937),
        ]),
        prop::sample::select(vec!["deg", "gon", "dms"]),
        any::<bool>(),
        prop::sample::select(vec![1i8, -1]),
        prop::sample::select(vec![1i8, -1]),
        0usize..2,
    )
        .prop_map(|(tl, il, tt, it, length, angle, swap, ps, rs, names)| {
            // A pattern with a space cannot be a whitespace-delimited field: use the joined
            // columns there.
            let fix = |t: TimeStyle, l: &Layout| match (t, l.delimiter) {
                (TimeStyle::Pattern, "whitespace") => TimeStyle::Joined,
                (t, _) => t,
            };
            Case {
                ts_time: fix(tt, &tl),
                incl_time: fix(it, &il),
                ts_layout: tl,
                incl_layout: il,
                length,
                angle,
                swap,
                pitch_sign: ps,
                roll_sign: rs,
                ts_names: names,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn any_layout_unit_time_and_axes_reads_like_the_default_file(c in case()) {
        check(&c);
    }
}

/// One fixed case of each option, so a failure names it.
#[test]
fn each_option_once() {
    let base = Case {
        ts_layout: Layout {
            delimiter: ";",
            decimal_comma: true,
            header: true,
            skip_lines: 2,
            order: vec![4, 3, 2, 1, 0],
            names: true,
        },
        incl_layout: Layout {
            delimiter: "\t",
            decimal_comma: false,
            header: false,
            skip_lines: 1,
            order: vec![2, 0, 1],
            names: false,
        },
        ts_time: TimeStyle::Joined,
        incl_time: TimeStyle::Pattern,
        length: ("mm", 1, 1000),
        angle: "gon",
        swap: true,
        pitch_sign: -1,
        roll_sign: 1,
        ts_names: 1,
    };
    check(&base);
    for (ts_time, incl_time) in [
        (TimeStyle::UnixS, TimeStyle::UnixMs),
        (TimeStyle::TimeOfDay, TimeStyle::Auto),
        (TimeStyle::Auto, TimeStyle::TimeOfDay),
    ] {
        check(&Case {
            ts_time,
            incl_time,
            length: ("ft", 3048, 10_000),
            angle: "dms",
            ..base.clone()
        });
    }
    check(&Case {
        length: ("usft", 1200, 3937),
        ts_layout: Layout {
            delimiter: "whitespace",
            decimal_comma: false,
            header: false,
            ..base.ts_layout.clone()
        },
        ..base.clone()
    });
}
