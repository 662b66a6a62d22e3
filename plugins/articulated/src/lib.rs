//! # articulated: what the four articulated species share
//!
//! The articulated stick figures of the Character Evolution Tool (thesis
//! section 4, "The Articulated Figures", and appendices B and C) all work the
//! same way; only their morphology differs. This library holds everything
//! they have in common, once:
//!
//! - [`plan`]: the body, a tree of rigid limbs with hierarchical joint angles
//!   (yaw and pitch; pitch only in 2D), and the head;
//! - [`kinematics`]: forward kinematics, the same code in 2D and 3D;
//! - [`motor`]: the motor program, one sine per joint angle at the figure's
//!   base frequency, half or double it (so every motion is periodic), either
//!   way from rest or, as a knee, one way only; and appendix B's periodic
//!   series generator;
//! - [`physics`]: appendix C's qualitative physics, with the four collision
//!   responses to the ground, and its constants (the defaults, and
//!   [`Params::planted`] for feet that grip);
//! - [`gesture`]: the gesture reward's three comparisons and the two motion
//!   scanning genes;
//! - [`fitness`]: the shared fitness functions and their manifest
//!   entries;
//! - [`gait`]: how the feet meet the ground (duty factor, lift-offs, slip,
//!   drag, heading) and the footprints drawn under a figure;
//! - [`behaviour`]: the four behaviour descriptors (feet on the ground, head
//!   height, time in the air) accumulated as the figure moves;
//! - [`skeleton`]: the figure as a skeleton and its pose, for animation
//!   export;
//! - [`figure`]: [`Figure`], the phenotype every articulated species builds,
//!   stepping at a fixed substep; [`draw`]: how it draws itself;
//! - [`checks`]: checks each species runs in its own tests.
//!
//! A species declares its own genes (the helpers here declare the shared
//! kinds: [`frequency_gene`], [`ratio_gene`], [`amplitude_gene`],
//! [`phase_gene`], [`declare_series`]; angles in
//! degrees, read in radians with `Genes::radians`), then
//! everything shared with [`declare_figure`]; it turns genes into a
//! [`Plan`], a [`Scan`] and a [`Style`], and builds a [`Figure`]:
//!
//! ```
//! use articulated::{Dim, Figure, Limb, Plan, Ratio, Scan, Sine, Style};
//! use phenotype_api::{Bounds, Phenotype, Rgba};
//!
//! // A torso with two swinging legs.
//! let mut plan = Plan::new(Dim::Planar, 1.0);
//! let torso = plan.add(Limb::new(None, 0.5, 0.0, 1.57)).unwrap();
//! for phase in [0.0, 3.14] {
//!     let leg = Limb::new(None, 0.8, 0.0, -1.57).pitching(Sine::new(0.5, Ratio::One, phase));
//!     plan.add(leg).unwrap();
//! }
//! plan.set_head(plan.end_node(torso)).unwrap();
//! let style = Style::new(Rgba::rgb(30, 60, 160), Bounds::new(-2.0, -0.5, 2.0, 2.5));
//! let mut figure = Figure::new(plan, Scan::default(), style).unwrap();
//! figure.step(1.0 / 60.0);
//! assert!(figure.head().is_some());
//! ```
//!
//! Units: figures are about one unit tall; gravity is 9.8 units/s².
//! Everything is deterministic: no randomness at all once the plan is built,
//! and no allocation per step. Transcendental functions (here and inside
//! glam, through its `libm` feature) come from the `libm` crate rather than
//! the platform's maths library, so the same genes move the same way on
//! every machine.

#![warn(missing_docs)]

pub mod behaviour;
pub mod checks;
pub mod draw;
pub mod figure;
pub mod fitness;
pub mod gait;
pub mod gesture;
pub mod kinematics;
pub mod motor;
pub mod physics;
pub mod plan;
pub mod skeleton;

pub use behaviour::Behaviour;
pub use figure::{declare_figure, Figure, FigureSlots, Style, CAPABILITIES, SUBSTEP};
pub use fitness::{declare_fitness, declare_front, declare_scan_genes, term, Tracker};
pub use gait::Gait;
pub use gesture::{GestureScorer, Scan, ScanGenes};
pub use kinematics::Pose;
pub use motor::{
    amplitude_gene, amplitude_gene_to, declare_series, frequency_gene, frequency_gene_over,
    phase_gene, ratio_gene, Clock, Ratio, Series, SeriesGenes, Sine, Way, FREQUENCY,
};
pub use physics::{Body, Params};
pub use plan::{Dim, Limb, Plan};
pub use skeleton::Rig;

pub use glam;
