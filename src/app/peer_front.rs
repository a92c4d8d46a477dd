//! Ports no original routine: what `sphm bench --peers` reads from DualSPHysics 4.4 and how it scores a surge front.
//!
//! DualSPHysics' `GaugesSWL_<name>.csv` (its `JGaugeSwl`: the free surface found along a
//! line of points, here the horizontal line at z = 0.03 m of CaseDambreakVal2D) has a
//! header row and `;`-separated rows whose `time [s]` and `swlx [m]` columns are the time
//! and the surface's x on that line: the surge front. Its case definition (`*_Def.xml`)
//! gives the particle spacing as `<definition dp="...">`.
//!
//! A front Z(T) (T = t sqrt(2 g / a), Z = x / a) of either code is scored as
//! `sphm validate dam-collapse` scores its own ([`crate::app::validate_dam`]): the errors
//! at Martin & Moyce's points before the front reaches the far wall, their mean and
//! largest |error| over T <= [`T_TARGET`], and the delay of the time origin that fits best
//! ([`best_time_shift`]).

use crate::app::validate_dam::{
    best_time_shift, front_errors, max_abs, mean_abs, TimeShift, T_TARGET,
};
use anyhow::{bail, Context, Result};

/// Header of DualSPHysics' gauge column holding the time.
pub const GAUGE_TIME_COLUMN: &str = "time [s]";
/// Header of DualSPHysics' gauge column holding the surface's x.
pub const GAUGE_X_COLUMN: &str = "swlx [m]";
/// DualSPHysics' CSV field separator.
pub const GAUGE_SEPARATOR: char = ';';

/// The rows (t, x) of a DualSPHysics `GaugesSWL_*.csv` text, `name` naming the file in
/// messages. A missing column, a row without either field, a field that is not a finite
/// number, or times that do not increase are refused, naming the line.
pub fn parse_gauges_swl(text: &str, name: &str) -> Result<Vec<(f64, f64)>> {
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        bail!(
            "{name} is empty: a header row `{GAUGE_TIME_COLUMN};{GAUGE_X_COLUMN};...` was expected"
        );
    };
    let columns: Vec<&str> = header.split(GAUGE_SEPARATOR).map(str::trim).collect();
    let column = |title: &str| {
        columns.iter().position(|c| *c == title).with_context(|| {
            format!("{name} line 1: no column `{title}` (the header is `{header}`)")
        })
    };
    let (it, ix) = (column(GAUGE_TIME_COLUMN)?, column(GAUGE_X_COLUMN)?);
    let mut rows: Vec<(f64, f64)> = Vec::new();
    for (k, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(GAUGE_SEPARATOR).map(str::trim).collect();
        let field = |i: usize, title: &str| -> Result<f64> {
            let s = fields.get(i).with_context(|| {
                format!("{name} line {}: no `{title}` field in `{line}`", k + 1)
            })?;
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!(
                        "{name} line {}: `{title}` = `{s}` is not a finite number",
                        k + 1
                    )
                })
        };
        let (t, x) = (field(it, GAUGE_TIME_COLUMN)?, field(ix, GAUGE_X_COLUMN)?);
        if let Some(&(t0, _)) = rows.last() {
            if t <= t0 {
                bail!(
                    "{name} line {}: time {t} does not follow {t0}: the rows must go forward in time",
                    k + 1
                );
            }
        }
        rows.push((t, x));
    }
    if rows.is_empty() {
        bail!("{name} has a header but no rows");
    }
    Ok(rows)
}

/// The particle spacing `dp` of a DualSPHysics case definition (`<definition dp="...">`),
/// `name` naming the file in messages.
pub fn case_dp(xml: &str, name: &str) -> Result<f64> {
    const TAG: &str = "<definition";
    const ATTRIBUTE: &str = "dp=\"";
    let tag = xml
        .find(TAG)
        .with_context(|| format!("{name}: no {TAG} ...> element (the case's geometry)"))?;
    let rest = &xml[tag + TAG.len()..];
    let end = rest.find('>').unwrap_or(rest.len());
    let element = &rest[..end];
    let at = element
        .find(ATTRIBUTE)
        .with_context(|| format!("{name}: {TAG}{element}> has no dp attribute"))?;
    let value = &element[at + ATTRIBUTE.len()..];
    let value = &value[..value.find('"').unwrap_or(value.len())];
    value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0)
        .with_context(|| format!("{name}: dp = \"{value}\" is not a positive number"))
}

/// A front Z(T) of the gauge rows (t, x): T = t `time_scale`, Z = x / `a`.
pub fn gauge_front(rows: &[(f64, f64)], a: f64, time_scale: f64) -> Vec<(f64, f64)> {
    rows.iter().map(|&(t, x)| (t * time_scale, x / a)).collect()
}

/// A front's score against Martin & Moyce (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrontScore {
    /// Martin & Moyce's points scored (T <= [`T_TARGET`], before the far wall).
    pub points: usize,
    /// Mean and largest |error| over them (NaN without any).
    pub mean: f64,
    pub max: f64,
    /// The best delay of the time origin and its errors.
    pub shift: Option<TimeShift>,
    /// T at which the front first reached `wall_z` (None: it did not).
    pub t_wall: Option<f64>,
    /// The last T of the front.
    pub t_end: f64,
}

/// The score of the front Z(T) (T increasing), the far wall at Z = `wall_z`: the points
/// up to the first T with Z >= `wall_z`, or to the front's end.
pub fn score_front(front: &[(f64, f64)], wall_z: f64) -> FrontScore {
    let t_wall = front.iter().find(|f| f.1 >= wall_z).map(|f| f.0);
    let t_end = front.last().map_or(0.0, |f| f.0);
    let t_last = t_wall.unwrap_or(t_end);
    let errors = front_errors(front, t_last);
    FrontScore {
        points: errors.iter().filter(|e| e.t <= T_TARGET).count(),
        mean: mean_abs(&errors),
        max: max_abs(&errors),
        shift: best_time_shift(front, t_last),
        t_wall,
        t_end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_definition_gives_its_spacing() {
        let xml = "<case><geometry>\n <definition dp=\"0.02\" units_comment=\"m\">\n \
                   <pointmin x=\"-1\" /></definition></geometry></case>";
        assert_eq!(case_dp(xml, "c.xml").unwrap(), 0.02);
        let err = case_dp("<case><definition units=\"m\"></case>", "c.xml").unwrap_err();
        assert!(format!("{err:#}").contains("no dp attribute"), "{err:#}");
        let err = case_dp("<definition dp=\"-1\">", "c.xml").unwrap_err();
        assert!(format!("{err:#}").contains("dp = \"-1\""), "{err:#}");
        assert!(case_dp("<case/>", "c.xml").is_err());
    }

    #[test]
    fn a_front_that_reaches_the_wall_is_scored_before_it() {
        // Martin & Moyce's first series as the front: no error at its own points; the
        // far wall at Z = 3 stops the scoring at the first sample past it.
        let (_, points) = crate::app::validate_dam::MARTIN_MOYCE[0];
        let s = score_front(points, 3.0);
        assert_eq!(s.t_wall, Some(2.950));
        assert_eq!(s.t_end, points.last().unwrap().0);
        let e = front_errors(points, 2.950);
        assert_eq!(s.points, e.iter().filter(|e| e.t <= T_TARGET).count());
        assert_eq!(s.mean, mean_abs(&e));
        // No wall within reach: the whole front is scored.
        let all = score_front(points, f64::INFINITY);
        assert_eq!(all.t_wall, None);
        assert!(all.points > s.points, "{all:?} {s:?}");
    }
}
