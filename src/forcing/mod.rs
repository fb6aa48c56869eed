//! Forcing protocols: the paper's inner-ring forcing (Eq. A1), its ring-edge rules, and the
//! spec of a ring response.

pub mod response_spec;
pub mod ring;

pub use response_spec::{initial_state, Method, RelaxationRecord, ResponseSpec, ToleranceCheck};
pub use ring::{EdgeRule, RingForcing};
