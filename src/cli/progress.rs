//! Progress display for long relaxations (stderr; hidden when stderr is not a terminal).

use indicatif::{ProgressBar, ProgressStyle};
use isojam::minimise::{Evaluation, Observer};

/// A spinner showing the iteration count and the current max|F|.
pub struct Spinner {
    bar: ProgressBar,
    total: usize,
}

impl Spinner {
    /// A spinner labelled `label`.
    pub fn new(label: &str) -> Self {
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {prefix} [{elapsed_precise}] {msg}")
                .expect("static template"),
        );
        bar.set_prefix(label.to_string());
        Spinner { bar, total: 0 }
    }

    /// Clears the spinner.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Spinner {
    fn observe(&mut self, _iter: usize, eval: &Evaluation, _dt: f64) {
        self.total += 1;
        if self.total.is_multiple_of(2000) {
            self.bar.set_message(format!(
                "{} iterations, max|F| = {:.3e}",
                self.total, eval.max_force
            ));
            self.bar.tick();
        }
    }
}
