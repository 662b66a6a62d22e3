//! Real time into fixed simulation steps: the one accumulator the grid
//! and every preview step their phenotypes with, so that they all move at
//! the speed the engine evaluates at ([`STEP_DT`] per step) and a slow
//! frame never snowballs into slower ones.

use crate::plugin::STEP_DT;

/// Real time longer than this in one frame (a stall, a window dragged) is
/// not caught up: the motion pauses instead of jumping. The window's camera
/// follows with the same bound.
pub const MAX_FRAME_SECONDS: f32 = 0.1;

/// At most this many steps per frame.
pub const MAX_STEPS_PER_FRAME: u32 = 8;

/// Seconds of real time not yet stepped.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FixedStep {
    owed: f32,
}

impl FixedStep {
    /// Adds `dt` seconds of real time (clamped to `[0, MAX_FRAME_SECONDS]`)
    /// and returns how many fixed steps are due now (at most
    /// [`MAX_STEPS_PER_FRAME`]); the remainder waits for the next frame.
    pub fn advance(&mut self, dt: f32) -> u32 {
        let dt = if dt.is_finite() {
            dt.clamp(0.0, MAX_FRAME_SECONDS)
        } else {
            0.0
        };
        self.owed = (self.owed + dt).min(STEP_DT * MAX_STEPS_PER_FRAME as f32);
        let mut steps = 0;
        while self.owed >= STEP_DT {
            self.owed -= STEP_DT;
            steps += 1;
        }
        steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_of_frames_is_sixty_steps_whatever_the_frame_rate() {
        for fps in [30.0, 60.0, 144.0] {
            let mut clock = FixedStep::default();
            let steps: u32 = (0..fps as u32).map(|_| clock.advance(1.0 / fps)).sum();
            assert!((59..=60).contains(&steps), "{fps} fps: {steps} steps");
        }
    }

    #[test]
    fn a_stall_is_not_caught_up_and_bad_time_is_none() {
        let mut clock = FixedStep::default();
        assert_eq!(clock.advance(5.0), (MAX_FRAME_SECONDS / STEP_DT) as u32);
        assert_eq!(clock.advance(0.0), 0, "nothing owed after the cap");
        assert_eq!(clock.advance(-1.0), 0);
        assert_eq!(clock.advance(f32::NAN), 0);
        assert_eq!(clock.advance(STEP_DT * 1.5), 1);
        assert_eq!(clock.advance(STEP_DT * 0.5), 1, "the half step owed");
    }
}
