//! A 300 MB line without a line end, and endless NULs (a `/dev/zero` given as a log), go
//! through the streaming reader without being held in memory (formats.md "Reading rules": a
//! line over 1 MiB is rejected without being held). A global allocator tracks the live heap.

mod common;

use shieldpose::pipeline::Pipeline;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Tracking;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let now = LIVE.fetch_add(l.size(), Ordering::Relaxed) + l.size();
        PEAK.fetch_max(now, Ordering::Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Ordering::Relaxed);
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Tracking = Tracking;

fn paper(file: &str) -> String {
    let p = common::shared().join("drives/paper_example").join(file);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_300_mb_line_and_endless_nuls_take_no_memory() {
    let ts: String = paper("ts.csv")
        .lines()
        .take(11)
        .map(|l| format!("{l}\n"))
        .collect();
    let incl: Vec<String> = paper("incl.csv")
        .lines()
        .skip(1)
        .take(740)
        .map(String::from)
        .collect();
    for (fill, total) in [(b'a', 300usize << 20), (0u8, 64 << 20)] {
        let mut p = Pipeline::from_project_json(&paper("project.json"), "ts.csv", "incl.csv")
            .expect("project");
        p.push_total_station(ts.as_bytes()).unwrap();
        p.end_total_station().unwrap();
        let head = format!("{}\n{}\n", incl[0], incl[1]);
        p.push_inclinometer(head.as_bytes()).unwrap();
        let chunk = vec![fill; 1 << 20];
        let before = LIVE.load(Ordering::Relaxed);
        PEAK.store(before, Ordering::Relaxed);
        for _ in 0..total >> 20 {
            p.push_inclinometer(&chunk).unwrap();
        }
        let grown = PEAK.load(Ordering::Relaxed) - before;
        assert!(
            grown < 4 << 20,
            "the heap grew by {grown} bytes over {total} bytes of one line"
        );
        let rest = format!("\n{}\n", incl[2..].join("\n"));
        p.push_inclinometer(rest.as_bytes()).unwrap();
        let o = p.finish().unwrap();
        let r = &o.inclinometer.rejections;
        assert_eq!(r.len(), 1);
        assert_eq!((r[0].line, r[0].column.as_str()), (3, "-"));
        assert_eq!(r[0].reason.to_string(), "line longer than 1 MiB");
        assert_eq!(o.inclinometer.rows_read, 740);
        // The stderr text names the line without quoting it.
        assert!(o.stderr_text().len() < 1000);
    }
}
