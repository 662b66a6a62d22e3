//! Checks on what a plugin draws, before anything reaches a renderer.

use phenotype_api::{DrawList, Point3, Shape};

use crate::fault::Fault;

/// The most a phenotype may draw in one frame. A frame over these limits is
/// capped (its first primitives kept) with a warning, so a runaway plugin
/// cannot stall the interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct DrawLimits {
    /// Most commands per frame.
    pub commands: usize,
    /// Most points per frame.
    pub points: usize,
    /// Most bytes of text per frame.
    pub text_bytes: usize,
}

impl Default for DrawLimits {
    fn default() -> Self {
        Self {
            commands: 100_000,
            points: 1_000_000,
            text_bytes: 1 << 20,
        }
    }
}

/// Caps a frame to `limits`: returns the warning when it had to cut.
pub fn cap_draw_list(list: &mut DrawList, limits: &DrawLimits) -> Option<String> {
    let (n_cmd, n_pts, n_txt) = (
        list.commands().len(),
        list.points().len(),
        list.text().len(),
    );
    if n_cmd <= limits.commands && n_pts <= limits.points && n_txt <= limits.text_bytes {
        return None;
    }
    // Keep the longest prefix of commands whose points and text fit.
    let keep = list
        .commands()
        .iter()
        .take(limits.commands)
        .take_while(|c| {
            (c.first as usize).saturating_add(c.count as usize) <= limits.points
                && (c.text_start as usize).saturating_add(c.text_len as usize) <= limits.text_bytes
        })
        .count();
    list.truncate(keep);
    Some(format!(
        "drawing capped: {n_cmd} primitives, {n_pts} points and {n_txt} bytes of text exceed \
         the limit of {} primitives, {} points and {} bytes per frame",
        limits.commands, limits.points, limits.text_bytes
    ))
}

/// Checks a draw list (after [`cap_draw_list`]): every command's ranges
/// inside the list, every point, width and size finite. Shapes this host does
/// not know are allowed (a newer plugin); the renderer skips them.
pub fn check_draw_list(list: &DrawList) -> Result<(), String> {
    let n_pts = list.points().len();
    if let Some(p) = list.points().iter().position(|p| !p.is_finite()) {
        return Err(format!("point {p} is {:?}", list.points()[p]));
    }
    for (i, c) in list.commands().iter().enumerate() {
        if list.points_of(c).is_none() {
            return Err(format!(
                "primitive {i} refers to points {}..+{} of {n_pts}",
                c.first, c.count
            ));
        }
        if !c.width.is_finite() || !c.size.is_finite() {
            return Err(format!(
                "primitive {i} has width {} and size {}",
                c.width, c.size
            ));
        }
        if c.shape == Shape::TEXT && list.text_of(c).is_none() {
            return Err(format!("primitive {i} refers to text outside the list"));
        }
    }
    Ok(())
}

/// Caps a drawing to `limits` and checks it (see [`crate::Phenotype::draw`]).
pub(crate) fn check_drawing(
    out: &mut DrawList,
    limits: &DrawLimits,
) -> Result<Option<String>, Fault> {
    let warning = cap_draw_list(out, limits);
    check_draw_list(out).map_err(|problem| Fault::BadOutput {
        call: "draw",
        problem,
    })?;
    Ok(warning)
}

/// A head must be a finite point.
pub(crate) fn check_head(p: Option<Point3>) -> Result<Option<Point3>, Fault> {
    match p {
        Some(p) if !p.is_finite() => Err(Fault::BadOutput {
            call: "head",
            problem: format!("the point {p:?} is not finite"),
        }),
        other => Ok(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phenotype_api::Rgba;

    #[test]
    fn non_finite_points_are_refused_and_oversized_lists_capped() {
        let mut list = DrawList::new();
        list.line([0.0, 0.0], [1.0, 1.0], Rgba::BLACK, 1.0);
        assert_eq!(check_draw_list(&list), Ok(()));
        list.disc([f32::NAN, 0.0], 1.0, Rgba::BLACK);
        assert!(check_draw_list(&list).unwrap_err().contains("NaN"));
        list.clear();
        for _ in 0..11 {
            list.line([0.0, 0.0], [1.0, 1.0], Rgba::BLACK, 1.0);
        }
        let small = DrawLimits {
            commands: 10,
            ..DrawLimits::default()
        };
        assert!(cap_draw_list(&mut list, &small).unwrap().contains("exceed"));
        assert_eq!(list.commands().len(), 10);
        assert_eq!(list.points().len(), 20);
        assert_eq!(check_draw_list(&list), Ok(()));
        assert_eq!(cap_draw_list(&mut list, &small), None);
        list.clear();
        list.circle([0.0, 0.0], f32::INFINITY, Rgba::BLACK, 1.0);
        assert!(check_draw_list(&list).is_err());
    }
}
