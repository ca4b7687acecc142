//! The output layer: one HDF5 file per run ([`RunFile`]) in the layout of the design document,
//! written from a small data model of its own ([`OutputFrame`], [`PointSet`], [`MeshFields`]), an
//! XDMF sidecar so ParaView opens the run ([`xdmf`]), and a reader for `grit info` and tests
//! ([`FileSummary`]).
//!
//! Layout:
//! ```text
//! /                 attributes: grit_version, scene_name, scene (RON text), start_time_unix [s]
//! /mesh/<body>/     vertices (n,3) [m], triangles (m,3), final per-triangle fields (wear/<model> [m^3], ...)
//! /snapshots/<k>/   attribute time [s]; fluid/{position, velocity, connectivity, <scalars>},
//!                   grains/{...}, mesh/<body>/{vertices (if moving), <per-triangle fields>}
//! /series/          time [s], dt [s] and one column per declared quantity, one row per step
//! /checkpoint/<k>/  the world's state taken with snapshot k, to resume bit for bit ([`checkpoint`])
//! ```
//! Every array is chunked and deflate-compressed; the file is flushed after each snapshot, so an
//! interrupted run leaves a readable file holding every complete snapshot.

pub mod checkpoint;
mod error;
mod model;
mod reader;
mod resume;
mod writer;
pub mod xdmf;

pub use checkpoint::CheckpointInfo;
pub use error::OutputError;
pub use model::{
    MeshFields, MeshGeometry, NamedScalars, NamedVectors, OutputFrame, PointSet, RunHeader,
    SeriesColumn, SeriesRow,
};
pub use reader::{FileSummary, MeshSummary, SnapshotSummary, read_vectors};
pub use writer::RunFile;
