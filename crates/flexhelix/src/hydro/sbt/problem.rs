//! The SBT problem: discretised centreline, filament radius a, viscosity eta, collocation rule,
//! kernel. Building it runs every check the solver needs (stability, scale, polyline shape).

use super::SbtError;
use super::kernel::{FreeSpace, Kernel};
use super::stability::{MAX_SEGMENTS, auto_segments, check_centreline, check_scale, stable_segment_range};
use crate::error::InvalidParameter;
use crate::geometry::{Centreline, Shape, check_polyline};
use std::sync::Arc;

/// Where the no-slip condition is imposed on segment alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Collocation {
    /// One point x_alpha = r(s_alpha) + a n(s_alpha) (the paper's choice).
    #[default]
    Point,
    /// The no-slip rows averaged over `points` equally spaced points
    /// r(s_alpha) + a (cos psi n + sin psi b), psi = 2 pi m / points, m = 0..points (2..=64).
    /// Restores the reciprocity (symmetry) of the resistance matrix that one point breaks.
    Averaged { points: usize },
}

impl Collocation {
    /// The names of the rules, as written in case files: `point`, `averaged`.
    pub const NAMES: &'static [&'static str] = &["point", "averaged"];
    /// Points averaged over by the `averaged` rule of case files.
    pub const AVERAGED_POINTS: usize = 8;

    /// `point`, or `averaged` with [`Collocation::AVERAGED_POINTS`] points.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "point" => Some(Collocation::Point),
            "averaged" => Some(Collocation::Averaged { points: Self::AVERAGED_POINTS }),
            _ => None,
        }
    }
    /// `point` or `averaged`.
    pub fn name(&self) -> &'static str {
        match self {
            Collocation::Point => "point",
            Collocation::Averaged { .. } => "averaged",
        }
    }
    /// `point`, or `averaged (M points)`.
    pub fn describe(&self) -> String {
        match self {
            Collocation::Point => "point".into(),
            Collocation::Averaged { points } => format!("averaged ({points} points)"),
        }
    }

    /// Number of surface points per segment.
    pub fn points(&self) -> usize {
        match self {
            Collocation::Point => 1,
            Collocation::Averaged { points } => *points,
        }
    }
}

/// Which point's rigid-body velocity is prescribed at collocation row alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VelocityPoint {
    /// U + Omega x r(s_alpha), the centreline (segment midpoint) velocity, as in the paper.
    #[default]
    Centreline,
    /// U + Omega x x_alpha at the surface collocation point(s), averaged like the rows. For
    /// averaged collocation the mean of the points is the midpoint, so this equals `Centreline`.
    Surface,
}

/// A validated SBT problem (SI units).
#[derive(Debug, Clone)]
pub struct SbtProblem {
    centreline: Arc<Centreline>,
    filament_radius: f64,
    viscosity: f64,
    collocation: Collocation,
    velocity_point: VelocityPoint,
    kernel: Arc<dyn Kernel>,
}

impl SbtProblem {
    /// Starts a problem for `shape`, filament radius a (m) and viscosity eta (Pa s). The number of
    /// segments is chosen by [`auto_segments`] unless [`SbtProblemBuilder::segments`] is given.
    pub fn builder(shape: Shape, filament_radius: f64, viscosity: f64) -> SbtProblemBuilder {
        SbtProblemBuilder {
            source: Source::Shape(shape),
            filament_radius,
            viscosity,
            segments: None,
            collocation: Collocation::Point,
            velocity_point: VelocityPoint::Centreline,
            kernel: Arc::new(FreeSpace::default()),
        }
    }

    /// Starts a problem for an already discretised centreline (checked against the stability
    /// limit h >= [`super::H_MIN_OVER_A`] a and N <= [`MAX_SEGMENTS`]).
    pub fn builder_from_centreline(
        centreline: Centreline,
        filament_radius: f64,
        viscosity: f64,
    ) -> SbtProblemBuilder {
        SbtProblemBuilder {
            source: Source::Centreline(centreline),
            filament_radius,
            viscosity,
            segments: None,
            collocation: Collocation::Point,
            velocity_point: VelocityPoint::Centreline,
            kernel: Arc::new(FreeSpace::default()),
        }
    }

    pub fn centreline(&self) -> &Centreline {
        &self.centreline
    }
    pub(crate) fn centreline_arc(&self) -> Arc<Centreline> {
        Arc::clone(&self.centreline)
    }
    /// Filament radius a.
    pub fn filament_radius(&self) -> f64 {
        self.filament_radius
    }
    /// Viscosity eta.
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }
    pub fn collocation(&self) -> Collocation {
        self.collocation
    }
    pub fn velocity_point(&self) -> VelocityPoint {
        self.velocity_point
    }
    /// Number of segments N.
    pub fn segments(&self) -> usize {
        self.centreline.len()
    }
    /// The flow kernel (free space unless [`SbtProblemBuilder::kernel`] gave another).
    pub fn kernel(&self) -> &dyn Kernel {
        &*self.kernel
    }
    pub(crate) fn kernel_arc(&self) -> Arc<dyn Kernel> {
        Arc::clone(&self.kernel)
    }
}

#[derive(Debug, Clone)]
enum Source {
    Shape(Shape),
    Centreline(Centreline),
}

/// Builder for [`SbtProblem`].
#[derive(Debug, Clone)]
pub struct SbtProblemBuilder {
    source: Source,
    filament_radius: f64,
    viscosity: f64,
    segments: Option<usize>,
    collocation: Collocation,
    velocity_point: VelocityPoint,
    kernel: Arc<dyn Kernel>,
}

impl SbtProblemBuilder {
    /// Number of segments N (must lie in [`stable_segment_range`]); ignored for a prebuilt
    /// centreline.
    pub fn segments(mut self, n: usize) -> Self {
        self.segments = Some(n);
        self
    }
    pub fn collocation(mut self, collocation: Collocation) -> Self {
        self.collocation = collocation;
        self
    }
    pub fn velocity_point(mut self, velocity_point: VelocityPoint) -> Self {
        self.velocity_point = velocity_point;
        self
    }
    /// The flow kernel (default [`FreeSpace`]).
    pub fn kernel(mut self, kernel: Arc<dyn Kernel>) -> Self {
        self.kernel = kernel;
        self
    }

    /// Validates and discretises.
    ///
    /// # Errors
    /// Non-positive a or eta, a bad collocation count, a shape the filament cannot follow (too
    /// thick for its curvature, too thin for double precision, a polyline with short, kinked or
    /// crossing edges), or a segment count outside the stable range.
    pub fn build(self) -> Result<SbtProblem, SbtError> {
        InvalidParameter::positive("filament_radius", self.filament_radius, " m")?;
        InvalidParameter::positive("viscosity", self.viscosity, " Pa s")?;
        if let Collocation::Averaged { points } = self.collocation
            && !(2..=64).contains(&points)
        {
            return Err(SbtError::BadCollocation { points });
        }
        let a = self.filament_radius;
        let centreline = match self.source {
            Source::Shape(shape) => {
                if let Shape::Polyline { points, closed } = &shape {
                    super::stability::check_edges(points, *closed, a)?;
                    check_polyline(points, *closed, a)?;
                }
                shape.validate()?;
                check_scale(&shape, a)?;
                let kappa = shape.max_curvature();
                if kappa > 0.0 && a * kappa >= 1.0 {
                    return Err(SbtError::TooThick { filament_radius: a, curvature_radius: 1.0 / kappa });
                }
                let n = match self.segments {
                    Some(n) => {
                        let range = stable_segment_range(&shape, a)?;
                        if !range.contains(&n) {
                            return Err(SbtError::SegmentsOutOfRange {
                                n,
                                min: *range.start(),
                                max: *range.end(),
                                reason: super::stability::range_reason(&shape, a, n),
                            });
                        }
                        n
                    }
                    None => auto_segments(&shape, a)?,
                };
                let c = shape.discretise(n)?;
                // The stable range bounds N by the total length only: a polyline edge cut into
                // short pieces can still fall below the stability limit.
                super::stability::check_segments(&c, a, self.segments.is_some())?;
                c
            }
            Source::Centreline(c) => {
                check_centreline(&c, a)?;
                c
            }
        };
        debug_assert!(centreline.len() <= MAX_SEGMENTS);
        Ok(SbtProblem {
            centreline: Arc::new(centreline),
            filament_radius: a,
            viscosity: self.viscosity,
            collocation: self.collocation,
            velocity_point: self.velocity_point,
            kernel: self.kernel,
        })
    }
}
