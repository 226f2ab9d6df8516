//! Holding a frame-time budget while the camera moves (the viewers: `glint view` and the
//! web page). On slow adapters (software rasterisers, integrated GPUs) a full-resolution
//! frame can take longer than a drag can wait for; while the camera moves the frame is
//! drawn at 1/d of the resolution per axis and shown enlarged (glint-gpu's
//! `Output::display`), d chosen from the last moving frames' times; when it stops, the next
//! frame is full resolution again.

/// The divisor of the drawing resolution while moving, from the measured frame times.
#[derive(Clone, Debug)]
pub struct DynamicResolution {
    /// The frame time to hold while moving, milliseconds.
    pub budget_ms: f64,
    /// The largest divisor (1/d of the resolution per axis).
    pub max_divisor: u32,
    divisor: u32,
    /// The moving frame before the last: its time and divisor.
    previous: Option<(f64, u32)>,
}

/// The viewers' budget: 50 ms a frame (20 frames a second) while the camera moves.
pub const DEFAULT_BUDGET_MS: f64 = 50.0;

impl DynamicResolution {
    /// A governor holding `budget_ms`, dividing the resolution by at most 4 per axis.
    pub fn new(budget_ms: f64) -> DynamicResolution {
        DynamicResolution {
            budget_ms,
            max_divisor: 4,
            divisor: 1,
            previous: None,
        }
    }

    /// The divisor now.
    pub fn divisor(&self) -> u32 {
        self.divisor
    }

    /// The divisor for the next frame: 1 when the camera is still; while it moves, from
    /// the slower of the last two moving frames (each brought to the current divisor: a
    /// frame's cost goes with its pixels, 1/d²; a frame the adapter only queued returns
    /// at once, the next one waits for it): the smallest d whose predicted time is within
    /// the budget, lowered only when the prediction at d − 1 is under 70% of it (no
    /// flicker between two).
    pub fn next(&mut self, moving: bool, last_moving_frame_ms: Option<f64>) -> u32 {
        if !moving {
            self.divisor = 1;
            self.previous = None;
            return 1;
        }
        let Some(last) = last_moving_frame_ms.filter(|t| t.is_finite() && *t > 0.0) else {
            return self.divisor;
        };
        let d = self.divisor as f64;
        let t = match self.previous {
            Some((p, pd)) => last.max(p * (pd as f64 / d) * (pd as f64 / d)),
            None => last,
        };
        self.previous = Some((last, self.divisor));
        // Predicted time at divisor e: t · (d/e)².
        let at = |e: f64| t * (d / e) * (d / e);
        let mut e = 1u32;
        while e < self.max_divisor && at(e as f64) > self.budget_ms {
            e += 1;
        }
        if e < self.divisor && at(e as f64) > 0.7 * self.budget_ms {
            e = self.divisor;
        }
        self.divisor = e.clamp(1, self.max_divisor);
        self.divisor
    }
}

impl Default for DynamicResolution {
    fn default() -> Self {
        DynamicResolution::new(DEFAULT_BUDGET_MS)
    }
}

/// The drawing size of a `w`×`h` view at divisor `d` (rounded up, at least 1).
pub fn reduced_size(w: usize, h: usize, d: u32) -> (usize, usize) {
    let d = d.max(1) as usize;
    (w.div_ceil(d).max(1), h.div_ceil(d).max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_frames_lower_the_resolution_until_the_budget_holds() {
        let mut g = DynamicResolution::new(50.0);
        assert_eq!(g.next(true, None), 1);
        // 400 ms at full resolution: 400/4 = 100 at 2, 400/9 = 44 at 3.
        assert_eq!(g.next(true, Some(400.0)), 3);
        // Measured 44 ms at 3: within the budget; at 2 it would be 100: stay.
        assert_eq!(g.next(true, Some(44.0)), 3);
        // The adapter got faster (10 ms at 3 → 22.5 at 2, 90 at 1), twice: 2.
        assert_eq!(g.next(true, Some(10.0)), 3);
        assert_eq!(g.next(true, Some(10.0)), 2);
        // Too slow even at the largest divisor: the largest.
        assert_eq!(g.next(true, Some(5000.0)), 4);
        // Still: full resolution at once.
        assert_eq!(g.next(false, Some(5000.0)), 1);
        assert_eq!(g.divisor(), 1);
    }

    #[test]
    fn fast_frames_keep_full_resolution() {
        let mut g = DynamicResolution::default();
        for _ in 0..10 {
            assert_eq!(g.next(true, Some(8.0)), 1);
        }
    }

    #[test]
    fn near_the_budget_it_does_not_flicker() {
        let mut g = DynamicResolution::new(50.0);
        assert_eq!(g.next(true, Some(120.0)), 2); // 120/4 = 30
                                                  // 30 ms at 2 predicts 120 at 1: stay at 2; 36 ms at 2 predicts 36·4 = 144: stay.
        assert_eq!(g.next(true, Some(30.0)), 2);
        assert_eq!(g.next(true, Some(36.0)), 2);
        // 9 ms at 2 predicts 36 at 1, over 70% of the budget (35): stay at 2.
        assert_eq!(g.next(true, Some(9.0)), 2);
        // 8 ms at 2 after 9: the slower predicts 36 at 1: stay; 8 again: 32: lower.
        assert_eq!(g.next(true, Some(8.0)), 2);
        assert_eq!(g.next(true, Some(8.0)), 1);
    }

    #[test]
    fn a_queued_frame_does_not_raise_the_resolution() {
        let mut g = DynamicResolution::new(50.0);
        assert_eq!(g.next(true, Some(2600.0)), 4);
        // The next frame only queued (4 ms): the one before still counts (2600 at 1 is
        // 162 at 4): stay at 4.
        assert_eq!(g.next(true, Some(4.0)), 4);
    }

    #[test]
    fn reduced_sizes_round_up() {
        assert_eq!(reduced_size(960, 540, 1), (960, 540));
        assert_eq!(reduced_size(961, 541, 2), (481, 271));
        assert_eq!(reduced_size(1, 1, 4), (1, 1));
    }
}
