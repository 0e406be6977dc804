//! The job codec round-trips every field bit for bit (NaN payloads, −0, texts with any UTF-8,
//! every rejection reason), and a cut or corrupted message is a typed error, never a panic.

use super::*;

fn job() -> Job {
    let polar = PolarObservation {
        azimuth_rad: 1.234_567_890_123,
        zenith_rad: std::f64::consts::FRAC_PI_2 - 1e-9,
        slope_m: 123.456_789,
        scale_factor: 1.000_012_5,
        curvature: 6.7e-8,
    };
    let def = CycleDef {
        id: "Zyklus 7 — 环".into(),
        rows: vec![
            CycleObs {
                prism: 0,
                xyz: Vector3::new(1e6 + 0.1, -2.5e6, 3.0),
                station: None,
                polar: None,
            },
            CycleObs {
                prism: 3,
                xyz: Vector3::new(-0.0, f64::MIN_POSITIVE, f64::MAX),
                station: Some(Vector3::new(10.0, 20.0, 30.5)),
                polar: Some(polar),
            },
        ],
        lo_ns: -5_000_000_000,
        hi_ns: i64::MAX,
        time: Time {
            ns: 1_700_000_000_123_456_789,
            kind: TimeKind::Iso,
            text: "2023-11-14T22:13:20.123456789Z".into(),
        },
        ring: Some("R-12".into()),
    };
    let samples = vec![
        [0.1, -0.2],
        [f64::from_bits(0x7ff8_0000_dead_beef), -0.0],
        [1e-300, 89.9],
    ];
    (41, def, samples)
}

fn bits(j: &Job) -> Vec<u64> {
    let (_, d, s) = j;
    let mut v: Vec<u64> = s.iter().flatten().map(|x| x.to_bits()).collect();
    for r in &d.rows {
        v.extend(r.xyz.iter().map(|x| x.to_bits()));
        v.extend(r.station.iter().flat_map(|s| s.iter().map(|x| x.to_bits())));
        v.extend(r.polar.iter().flat_map(|p| {
            [
                p.azimuth_rad,
                p.zenith_rad,
                p.slope_m,
                p.scale_factor,
                p.curvature,
            ]
            .map(f64::to_bits)
        }));
    }
    v
}

fn every_reason() -> Vec<Reason> {
    vec![
        Reason::Line(LineError::TooLong),
        Reason::Line(LineError::InvalidUtf8),
        Reason::Line(LineError::OpenQuote),
        Reason::Missing("pitch"),
        Reason::Empty("x"),
        Reason::TooManyFields { got: 9, header: 4 },
        Reason::Number("'1,2.3'".into()),
        Reason::NonFinite("inf".into()),
        Reason::Time("yesterday".into()),
        Reason::TimeKind {
            kind: TimeKind::Numeric.as_str(),
            log: TimeKind::Iso.as_str(),
            raw: "'12.5'".into(),
        },
        Reason::Earlier("'2024-01-01T00:00:00Z'".into()),
        Reason::UnknownPrism("P9".into()),
        Reason::OutsideRange(10.5),
        Reason::Dms("'12.6075'".into()),
        Reason::SensorRange("X".into()),
        Reason::Nivel("?".into()),
        Reason::NoStation,
        Reason::ZeroAcceleration,
    ]
}

fn end() -> ReadEnd {
    let rej = |line, column: &str, reason| Rejection {
        line,
        column: column.into(),
        reason,
    };
    ReadEnd {
        ts: Tally {
            kind: Some(TimeKind::Iso),
            read: 1234,
            accepted: 1200,
            rejections: vec![rej(3, "x", Reason::UnknownPrism("Q".into()))],
        },
        incl: Tally {
            kind: None,
            read: usize::MAX >> 1,
            accepted: 0,
            rejections: every_reason()
                .into_iter()
                .enumerate()
                .map(|(k, r)| rej(k as u64 + 2, if k % 2 == 0 { "-" } else { "pitch" }, r))
                .collect(),
        },
        outside: 17,
    }
}

fn message() -> Vec<u8> {
    let mut w = JobWriter::default();
    w.begin(22_000, true);
    w.job(&job());
    let (i, mut d, _) = job();
    d.ring = None;
    d.rows.clear();
    d.time.kind = TimeKind::Numeric;
    w.job(&(i + 1, d, Vec::new()));
    w.end(&end());
    w.take()
}

fn records(b: &[u8]) -> Result<Vec<Record>, JobCodecError> {
    let mut r = JobReader::new(b);
    let mut v = Vec::new();
    while let Some(x) = r.next_record()? {
        v.push(x);
    }
    Ok(v)
}

#[test]
fn every_field_round_trips_bit_for_bit() {
    let got = records(&message()).unwrap();
    assert_eq!(got.len(), 4);
    assert_eq!(
        got[0],
        Record::Begin {
            cycles: 22_000,
            rings: true
        }
    );
    let Record::Job(j) = &got[1] else {
        panic!("{:?}", got[1]);
    };
    let want = job();
    assert_eq!(bits(j), bits(&want));
    assert_eq!(
        (j.0, &j.1.id, &j.1.time, &j.1.ring),
        (want.0, &want.1.id, &want.1.time, &want.1.ring)
    );
    assert_eq!((j.1.lo_ns, j.1.hi_ns), (want.1.lo_ns, want.1.hi_ns));
    assert_eq!(j.1.rows.iter().map(|r| r.prism).collect::<Vec<_>>(), [0, 3]);
    let Record::Job(j2) = &got[2] else {
        panic!("{:?}", got[2]);
    };
    assert_eq!(
        (
            j2.0,
            j2.1.ring.as_ref(),
            j2.1.rows.len(),
            j2.2.len(),
            j2.1.time.kind
        ),
        (42, None, 0, 0, TimeKind::Numeric)
    );
    // Every reason, with its text as the user reads it.
    assert_eq!(got[3], Record::End(Box::new(end())));
    let Record::End(e) = &got[3] else {
        unreachable!()
    };
    let texts: Vec<String> = e
        .incl
        .rejections
        .iter()
        .map(|r| r.reason.to_string())
        .collect();
    let want: Vec<String> = every_reason().iter().map(|r| r.to_string()).collect();
    assert_eq!(texts, want);
    assert_eq!(e.incl.clone().into_state().rejections.len(), 18);
}

#[test]
fn a_cut_or_corrupted_message_is_a_typed_error() {
    let m = message();
    // Every cut inside a record fails (cuts between records are whole messages).
    let bounds = {
        let mut w = JobWriter::default();
        w.begin(22_000, true);
        let a = w.take().len();
        w.job(&job());
        let b = a + w.take().len();
        let (i, mut d, _) = job();
        d.ring = None;
        d.rows.clear();
        d.time.kind = TimeKind::Numeric;
        w.job(&(i + 1, d, Vec::new()));
        let c = b + w.take().len();
        [0, a, b, c, m.len()]
    };
    for cut in 0..m.len() {
        let r = records(&m[..cut]);
        if bounds.contains(&cut) {
            assert!(r.is_ok(), "cut at {cut}");
        } else {
            assert_eq!(r, Err(JobCodecError::Truncated { at: cut }), "cut at {cut}");
        }
    }
    let mut bad = m.clone();
    bad[0] = 9;
    assert_eq!(
        records(&bad),
        Err(JobCodecError::Tag {
            what: "record",
            tag: 9,
            at: 0
        })
    );
    // A role the core does not know.
    let mut w = JobWriter::default();
    let mut e = end();
    e.ts.rejections = vec![Rejection {
        line: 1,
        column: "q".into(),
        reason: Reason::Missing("no-such-role"),
    }];
    w.end(&e);
    let m = w.take();
    assert!(
        matches!(
            records(&m),
            Err(JobCodecError::Tag {
                what: "field role",
                tag: 255,
                ..
            })
        ),
        "{:?}",
        records(&m)
    );
}
