//! Extra per-cycle outputs (the steering CSV, the ring table, ...): an observer sees every cycle
//! result as it is emitted, in cycle order, in a collecting and a streaming run alike.

use super::CycleResult;

/// What a run knows of its size when its cycles are fixed, before the first cycle result: for
/// an observer to reserve its memory at once (in the wasm, growing dozens of vectors by doubling
/// was a tenth of the solver's time). No output may depend on it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunSize {
    /// Cycles of the total-station log (each gives one cycle result).
    pub cycles: usize,
    /// At most this many inclinometer samples are kept in all (`Pipeline::keep_samples`).
    pub kept_samples: usize,
}

/// Takes each cycle result in cycle order; `finish` after the last one.
pub trait CycleObserver: Send {
    /// The run's size, once, before the first cycle (default: nothing to reserve).
    fn begin(&mut self, _size: RunSize) {}
    fn cycle(&mut self, c: &CycleResult) -> std::io::Result<()>;
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The run's observers; the first write error is kept and stops further writing.
#[derive(Default)]
pub(crate) struct Observers {
    list: Vec<Box<dyn CycleObserver>>,
    error: Option<std::io::Error>,
}

impl std::fmt::Debug for Observers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Observers({})", self.list.len())
    }
}

impl Observers {
    pub(crate) fn add(&mut self, o: Box<dyn CycleObserver>) {
        self.list.push(o);
    }

    pub(crate) fn begin(&mut self, size: RunSize) {
        for o in &mut self.list {
            o.begin(size);
        }
    }

    pub(crate) fn cycle(&mut self, c: &CycleResult) {
        if self.error.is_some() {
            return;
        }
        for o in &mut self.list {
            if let Err(e) = o.cycle(c) {
                self.error = Some(e);
                return;
            }
        }
    }

    /// Finishes every observer; the first error of the run, if any.
    pub(crate) fn finish(&mut self) -> std::io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        for o in &mut self.list {
            o.finish()?;
        }
        self.list.clear();
        Ok(())
    }
}
