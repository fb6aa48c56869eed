//! Forcing protocols: the paper's inner-ring forcing (Eq. A1), its ring-edge rules, where a
//! ring sits, and the spec of a ring response.

pub mod placement;
pub mod response_spec;
pub mod ring;

pub use placement::{check_r_in, Ring, R_IN_MIN};
pub use response_spec::{initial_state, Method, RelaxationRecord, ResponseSpec, ToleranceCheck};
pub use ring::{EdgeRule, RingForcing};
