//! `report.json`: the analysis (the members of `analyze --json`), then what the report
//! folder holds: `pictures` (file, title, caption, size of each PNG written) and `viewer`
//! (what the page's WebGL viewer embeds).

use serde::Serialize;

use super::Analysis;
use super::pictures::{Picture, PictureInfo};
use super::viewer::ViewerInfo;

/// The contents of `report.json`.
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    /// `input`, `diagnosis`, `curvature`, `normalization`, `symmetry`, `failures`.
    #[serde(flatten)]
    pub analysis: &'a Analysis,
    /// The pictures written, in the page's order.
    pub pictures: Vec<PictureInfo>,
    /// The viewer's mesh and fields.
    pub viewer: &'a ViewerInfo,
}

impl<'a> Report<'a> {
    /// The report of an analysis, its pictures and its viewer.
    pub fn new(analysis: &'a Analysis, pictures: &[Picture], viewer: &'a ViewerInfo) -> Self {
        Self {
            analysis,
            pictures: pictures.iter().filter_map(Picture::info).collect(),
            viewer,
        }
    }
}
