//! A wall-clock deadline that HiGHS checks through its interrupt callbacks.
//!
//! HiGHS's own `time_limit` is not always honoured inside a MIP solve
//! (upstream ERGO-Code/HiGHS#885 and #2226: one outer-approximation master
//! here ran for minutes past it). So every run with a time limit also
//! registers a callback on the MIP, simplex and interior-point interrupt
//! points that asks HiGHS to stop once the deadline has passed; HiGHS then
//! ends with `ReachedInterrupt`, reported as the time limit.

use std::os::raw::{c_char, c_int, c_void};
use std::time::{Duration, Instant};

use highs_sys::{
    kHighsCallbackIpmInterrupt, kHighsCallbackMipInterrupt, kHighsCallbackSimplexInterrupt,
    kHighsStatusError, HighsCallbackDataIn, HighsCallbackDataOut, Highs_setCallback,
    Highs_startCallback, Highs_stopCallback,
};

/// The moment a run must stop by; registered with a HiGHS instance by
/// [`Deadline::install`] and kept alive (boxed, so it does not move) for as
/// long as that instance may run.
pub(crate) struct Deadline {
    at: Instant,
}

/// The interrupt callback: asks HiGHS to stop once the deadline has passed.
unsafe extern "C" fn interrupt_after_deadline(
    _callback_type: c_int,
    _message: *const c_char,
    _data_out: *const HighsCallbackDataOut,
    data_in: *mut HighsCallbackDataIn,
    user_data: *mut c_void,
) {
    if data_in.is_null() || user_data.is_null() {
        return;
    }
    // SAFETY: `user_data` is the boxed `Deadline` that `install` registered,
    // which outlives every run of the instance; `data_in` is HiGHS's input
    // struct for this call, valid for its duration.
    unsafe {
        let deadline = &*(user_data as *const Deadline);
        if Instant::now() >= deadline.at {
            (*data_in).user_interrupt = 1;
        }
    }
}

impl Deadline {
    /// `seconds` from now; `None` when that is not a representable moment
    /// (infinite, NaN or too far away): there is nothing to enforce then.
    pub(crate) fn after(seconds: f64) -> Option<Box<Deadline>> {
        if seconds.is_nan() {
            return None;
        }
        let span = Duration::try_from_secs_f64(seconds.max(0.0)).ok()?;
        Instant::now()
            .checked_add(span)
            .map(|at| Box::new(Deadline { at }))
    }

    /// Registers the deadline with the HiGHS instance `highs`.
    ///
    /// # Safety
    ///
    /// `highs` must be a live HiGHS instance, and `self` must stay alive
    /// (and in place) for as long as that instance runs.
    pub(crate) unsafe fn install(&self, highs: *mut c_void) -> Result<(), String> {
        let data = self as *const Deadline as *mut c_void;
        // SAFETY: the caller guarantees `highs` is live and `self` outlives its runs.
        unsafe {
            if Highs_setCallback(highs, Some(interrupt_after_deadline), data) == kHighsStatusError {
                return Err("HiGHS refused the interrupt callback".into());
            }
            for kind in [
                kHighsCallbackMipInterrupt,
                kHighsCallbackSimplexInterrupt,
                kHighsCallbackIpmInterrupt,
            ] {
                if Highs_startCallback(highs, kind) == kHighsStatusError {
                    return Err(format!("HiGHS refused interrupt callback {kind}"));
                }
            }
        }
        Ok(())
    }

    /// Unregisters the deadline from `highs`, so that the instance can run
    /// again (in a session) after `self` is gone.
    ///
    /// # Safety
    ///
    /// `highs` must be a live HiGHS instance.
    pub(crate) unsafe fn remove(&self, highs: *mut c_void) {
        // SAFETY: the caller guarantees `highs` is live; a callback that was
        // not started is stopped without harm.
        unsafe {
            for kind in [
                kHighsCallbackMipInterrupt,
                kHighsCallbackSimplexInterrupt,
                kHighsCallbackIpmInterrupt,
            ] {
                Highs_stopCallback(highs, kind);
            }
            Highs_setCallback(highs, None, std::ptr::null_mut());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use highs::{ColProblem, HighsModelStatus, Sense};

    /// A market-split instance (Cornuéjols and Dawande 1999): 4 equality rows
    /// of random weights over 40 binaries, each row at half its sum. Such
    /// instances take branch-and-bound far longer than a second.
    fn market_split() -> ColProblem {
        let (m, n) = (4, 40);
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % 100) as f64
        };
        let a: Vec<Vec<f64>> = (0..m).map(|_| (0..n).map(|_| next()).collect()).collect();
        let mut problem = ColProblem::default();
        let rows: Vec<_> = a
            .iter()
            .map(|row| {
                let half = (row.iter().sum::<f64>() / 2.0).floor();
                problem.add_row(half..=half)
            })
            .collect();
        for j in 0..n {
            let entries: Vec<_> = rows.iter().zip(&a).map(|(&r, row)| (r, row[j])).collect();
            problem.add_integer_column(0.0, 0.0..=1.0, entries);
        }
        problem
    }

    #[test]
    fn the_callback_stops_a_mip_at_the_deadline_without_highs_own_limit() {
        let mut model = market_split().optimise(Sense::Minimise);
        model.make_quiet();
        model.set_option("threads", 1);
        let clock = Instant::now();
        let deadline = Deadline::after(0.3).expect("a near deadline");
        // SAFETY: the model is live and `deadline` outlives its run.
        unsafe { deadline.install(model.as_mut_ptr()) }.unwrap();
        let solved = model.solve();
        let seconds = clock.elapsed().as_secs_f64();
        assert_eq!(solved.status(), HighsModelStatus::ReachedInterrupt);
        assert!(seconds < 5.0, "stopped after {seconds} s");
    }

    #[test]
    fn a_deadline_too_far_away_is_none() {
        assert!(Deadline::after(f64::INFINITY).is_none());
        assert!(Deadline::after(f64::NAN).is_none());
        assert!(Deadline::after(1e300).is_none());
        assert!(
            Deadline::after(-1.0).is_some(),
            "a past deadline stops at once"
        );
    }
}
