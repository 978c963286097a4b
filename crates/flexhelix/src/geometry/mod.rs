//! Geometry of the undeformed filament: the helix of Eq. (1) and its frame (Eq. 2), the other
//! centreline shapes, their cut into straight segments, and the checks a polyline must pass.

mod centreline;
mod frame;
mod helix;
mod polyline;
mod shape;

pub use centreline::{Centreline, Segment, perpendicular};
pub use frame::Frame;
pub use helix::Helix;
pub use polyline::{MAX_POLYLINE_TURN_DEG, check_polyline, segment_distance};
pub use shape::{CurveDiscretisation, Shape};

use crate::error::InvalidParameter;

/// Invalid geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeometryError {
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    #[error("pitch = {value:e} m: must be nonzero and finite (negative means left-handed)")]
    BadPitch { value: f64 },
    #[error("turns = {value}: must be positive and finite (a fraction of a turn is allowed)")]
    BadTurns { value: f64 },
    #[error(
        "filament_radius = {filament_radius:e} m is not smaller than the helix radius {radius:e} m: \
         the filament must be thinner than the coil (a < R)"
    )]
    TooThick { filament_radius: f64, radius: f64 },
    #[error(
        "neighbouring turns overlap: their centrelines come within {distance:e} m, less than the \
         filament diameter 2a = {diameter:e} m; increase |pitch| or reduce filament_radius"
    )]
    Overlap { distance: f64, diameter: f64 },
    #[error("invalid polyline: {reason}")]
    BadPolyline { reason: String },
    #[error("{n} segments: the shape needs at least {min} (one per polyline edge)")]
    TooFewSegments { n: usize, min: usize },
    #[error(
        "the distance from point {from} to point {to} is {length:e} m; coordinates must stay below \
         about 1e150 m so that lengths are finite"
    )]
    PolylineTooLarge { from: usize, to: usize, length: f64 },
    #[error(
        "the polyline turns by {turn_deg:.1} deg at point {point}; at most {MAX_POLYLINE_TURN_DEG} deg \
         is allowed (a sharper kink folds the filament onto itself)"
    )]
    PolylineKink { turn_deg: f64, point: usize },
    #[error(
        "the edges from point {first} and from point {second} come within {distance:e} m, less than \
         the filament diameter 2a = {diameter:e} m: the filament would pass through itself"
    )]
    PolylineSelfCrossing { first: usize, second: usize, distance: f64, diameter: f64 },
}
