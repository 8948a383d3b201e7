//! What each control period's first evaluation records for the accessors (the law's
//! outputs, the virtual leaders, the measured states), double-buffered so that a failed
//! evaluation leaves the last good one.

use nalgebra::RealField;
use vtol_control::{HeadingState, LawOutput};
use vtol_dynamics::VehicleState;

use crate::virtual_leader::VirtualLeader;

/// One follower's recorded evaluation. The full `ControlOutput` with its diagnostics
/// is recomputed from it on demand (`Formation::outputs`).
#[derive(Clone, Copy)]
pub(crate) struct Record<T: RealField + Copy> {
    /// The state the law saw (with sensor noise, if any).
    pub(crate) measured: VehicleState<T>,
    /// The law's output.
    pub(crate) law: LawOutput<T>,
    /// The virtual leader (an orphan keeps its last one).
    pub(crate) vl: VirtualLeader<T>,
    /// Whether the reference was the orphan's hold (`Cold::held`) rather than `vl`'s.
    pub(crate) held: bool,
    /// The heading logic state the law ran with (the hysteresis' memory: the next
    /// recording evaluation selects from the last good one).
    pub(crate) heading: HeadingState,
}

/// What each period's first evaluation recorded, double-buffered: the evaluation writes
/// `[Agents::cur ^ 1]`, which becomes current only once every agent has succeeded (a
/// failed evaluation leaves the accessors on the last good one). Kept by slot in one
/// dense array (`Agents::records`): every step writes one.
pub(crate) type Records<T> = [Record<T>; 2];

/// Record `cur` of a pair (see [`Records`]).
#[inline]
pub(crate) fn current<T: RealField + Copy>(rec: &Records<T>, cur: usize) -> &Record<T> {
    let [a, b] = rec;
    if cur == 0 { a } else { b }
}
