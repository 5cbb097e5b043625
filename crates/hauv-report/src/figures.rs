//! The paper's Figs. 3–8 as SVG (plotters, no system libraries), and in the `allocation`
//! actuation mode the allocation's demanded vs achieved forces and the actuator commands.

use hauv_sim::{Record, Run};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A named curve.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Draw dashed (references).
    pub dashed: bool,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn series(name: &str, recs: &[Record], k: usize, f: impl Fn(&Record) -> f64) -> Series {
    Series {
        name: name.into(),
        points: recs.iter().map(|r| (r.t, f(r))).collect(),
        color: PALETTE[k % 6],
        dashed: false,
    }
}

/// Points beyond this magnitude on either axis are off the scale of any quantity a figure
/// shows (a hand-edited input can hold 1.7e308): left out of the axes and of the drawing,
/// so that an axis always spans a range whose tick marks plotters can place.
pub const OFF_SCALE: f64 = 1e150;

fn on_scale(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite() && p.0.abs() <= OFF_SCALE && p.1.abs() <= OFF_SCALE
}

fn bounds(all: &[Series]) -> ((f64, f64), (f64, f64)) {
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    for s in all {
        for (x, y) in &s.points {
            if on_scale(&(*x, *y)) {
                xs = (xs.0.min(*x), xs.1.max(*x));
                ys = (ys.0.min(*y), ys.1.max(*y));
            }
        }
    }
    let pad = |(a, b): (f64, f64)| {
        if !a.is_finite() {
            return (0.0, 1.0);
        }
        let w = (b - a).abs().max(1e-9 * a.abs().max(1.0)).max(1e-12);
        (a - 0.05 * w, b + 0.05 * w)
    };
    (pad(xs), pad(ys))
}

/// A drawing area of an SVG figure.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// A figure result: the SVG or why it could not be drawn.
pub type R<T> = Result<T, String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// One panel: title, axis labels with units, curves and a legend.
///
/// # Example
/// ```
/// use hauv_report::figures::{Series, color, figure, panel};
/// let s = Series { name: "depth".into(), points: vec![(0.0, 0.0), (1.0, 2.0)], color: color(0), dashed: false };
/// let svg = figure((400, 300), 1, 1, |a| panel(&a[0], "depth", "t [s]", "z [m]", std::slice::from_ref(&s), true)).unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("depth"));
/// ```
pub fn panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    all: &[Series],
    invert_y: bool,
) -> R<()> {
    let mut chart = chart(area, title, x_label, y_label, all, invert_y)?;
    for s in all {
        let style = ShapeStyle::from(&s.color).stroke_width(if s.dashed { 1 } else { 2 });
        let color = s.color;
        if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied().filter(on_scale),
                    6,
                    4,
                    style,
                ))
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied().filter(on_scale),
                    style,
                ))
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// The legend box of a panel.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, position: SeriesLabelPosition) -> R<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(err)
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The axes, caption and grid of a panel sized to its series.
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    x_label: &str,
    y_label: &str,
    all: &[Series],
    invert_y: bool,
) -> R<Chart<'a, 'b>> {
    let ((x0, x1), (y0, y1)) = bounds(all);
    let (ya, yb) = if invert_y { (y1, y0) } else { (y0, y1) };
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 17))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(62)
        .build_cartesian_2d(x0..x1, ya..yb)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// A panel of point clouds (one colour per series) and optional lines (dashed series are
/// drawn as lines, e.g. y = x).
///
/// # Example
/// ```
/// use hauv_report::figures::{Series, color, figure, scatter_panel};
/// let s = Series { name: "runs".into(), points: vec![(1.0, 2.0), (2.0, 3.0)], color: color(1), dashed: false };
/// let svg = figure((400, 300), 1, 1, |a| scatter_panel(&a[0], "bound", "x", "y", std::slice::from_ref(&s))).unwrap();
/// assert!(svg.contains("<circle"));
/// ```
pub fn scatter_panel(
    area: &Area,
    title: &str,
    x_label: &str,
    y_label: &str,
    all: &[Series],
) -> R<()> {
    let mut chart = chart(area, title, x_label, y_label, all, false)?;
    for s in all {
        let color = s.color;
        if s.dashed {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied().filter(on_scale),
                    color.stroke_width(1),
                ))
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        } else {
            chart
                .draw_series(
                    s.points
                        .iter()
                        .filter(|p| on_scale(p))
                        .map(|p| Circle::new(*p, 2, color.filled())),
                )
                .map_err(err)?
                .label(s.name.clone())
                .legend(move |(x, y)| Circle::new((x + 9, y), 3, color.filled()));
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

/// The palette colour `k`.
///
/// # Example
/// ```
/// use hauv_report::figures::color;
/// assert_eq!(color(0), color(6)); // a palette of six, cycled
/// assert_ne!(color(0), color(1));
/// ```
pub fn color(k: usize) -> RGBColor {
    PALETTE[k % PALETTE.len()]
}

/// Renders a figure of `rows` × `cols` panels into an SVG string.
///
/// # Example
/// ```
/// let svg = hauv_report::figures::figure((200, 100), 1, 2, |a| {
///     assert_eq!(a.len(), 2); // one area per panel
///     Ok(())
/// }).unwrap();
/// assert!(svg.contains("width=\"200\""));
/// ```
pub fn figure(
    size: (u32, u32),
    rows: usize,
    cols: usize,
    draw: impl Fn(&[Area]) -> R<()>,
) -> R<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((rows, cols));
        draw(&areas)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

const XYZ: [&str; 3] = ["x (north)", "y (east)", "z (down)"];
const ANG: [&str; 3] = ["φ (roll)", "θ (pitch)", "ψ (yaw)"];

/// All six figures, by file name.
///
/// # Example
/// ```
/// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
/// let figs = hauv_report::figures::all_figures(&run).unwrap();
/// assert_eq!(figs.len(), 6);
/// assert!(figs.iter().all(|(name, svg)| name.ends_with(".svg") && svg.starts_with("<svg")));
/// ```
pub fn all_figures(run: &Run) -> R<Vec<(&'static str, String)>> {
    let r = &run.log.records;
    let deg = 180.0 / std::f64::consts::PI;
    let fig3 = figure((1100, 520), 1, 2, |a| {
        let plan = vec![
            Series {
                name: "vehicle".into(),
                points: r.iter().map(|x| (x.eta[1], x.eta[0])).collect(),
                color: PALETTE[0],
                dashed: false,
            },
            Series {
                name: "reference η_d".into(),
                points: r.iter().map(|x| (x.eta_d[1], x.eta_d[0])).collect(),
                color: PALETTE[1],
                dashed: true,
            },
        ];
        panel(
            &a[0],
            "Fig. 3a — plan view",
            "east y [m]",
            "north x [m]",
            &plan,
            false,
        )?;
        let depth = vec![
            series("depth z", r, 0, |x| x.eta[2]),
            Series {
                dashed: true,
                ..series("reference z_d", r, 1, |x| x.eta_d[2])
            },
        ];
        panel(
            &a[1],
            "Fig. 3b — depth (down is down)",
            "t [s]",
            "depth z [m]",
            &depth,
            true,
        )
    })?;
    let fig4 = figure((1100, 900), 3, 1, |a| {
        let pos: Vec<Series> = (0..3)
            .map(|i| series(&format!("η̃ {}", XYZ[i]), r, i, |x| x.eta_tilde[i]))
            .collect();
        panel(
            &a[0],
            "Fig. 4a — position error η̃ = η − η_d",
            "t [s]",
            "[m]",
            &pos,
            false,
        )?;
        let ang: Vec<Series> = (0..3)
            .map(|i| {
                series(&format!("η̃ {}", ANG[i]), r, i + 3, |x| {
                    x.eta_tilde[i + 3] * deg
                })
            })
            .collect();
        panel(
            &a[1],
            "Fig. 4b — attitude error",
            "t [s]",
            "[deg]",
            &ang,
            false,
        )?;
        let vel: Vec<Series> = (0..3)
            .map(|i| {
                series(&format!("dη̃/dt {}", XYZ[i]), r, i, |x| {
                    x.eta_tilde_dot[i]
                })
            })
            .collect();
        panel(
            &a[2],
            "Fig. 4c — velocity error dη̃/dt = Jν − η̇_d",
            "t [s]",
            "[m/s]",
            &vel,
            false,
        )
    })?;
    let fig5 = figure((1100, 640), 2, 1, |a| {
        panel(
            &a[0],
            "Fig. 5a — battery position ε_p (surge axis)",
            "t [s]",
            "ε_p,x [mm]",
            &[series("ε_p", r, 0, |x| x.eps_p * 1e3)],
            false,
        )?;
        panel(
            &a[1],
            "Fig. 5b — water in the ballast tank ε_b",
            "t [s]",
            "ε_b [kg]",
            &[series("ε_b", r, 1, |x| x.eps_b)],
            false,
        )
    })?;
    let l = r.first().map(|x| x.beta.len() / 6).unwrap_or(0);
    let names = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let fig6 = figure((1200, 900), 3, 2, |a| {
        for (i, area) in a.iter().enumerate() {
            let s: Vec<Series> = (0..l)
                .map(|j| {
                    series(&format!("β_{},{}", i + 1, j + 1), r, j, |x| {
                        x.beta[i * l + j]
                    })
                })
                .collect();
            panel(
                area,
                &format!("Fig. 6 — β_{} ({})", i + 1, names[i]),
                "t [s]",
                "β [N, N·m]",
                &s,
                false,
            )?;
        }
        Ok(())
    })?;
    let fig7 = figure((1100, 700), 2, 1, |a| {
        let z1: Vec<Series> = (0..6)
            .map(|i| series(&format!("z₁,{}", i + 1), r, i, |x| x.z1[i]))
            .collect();
        panel(
            &a[0],
            "Fig. 7a — z₁ = η̃ + κ∫η̃",
            "t [s]",
            "[m, rad]",
            &z1,
            false,
        )?;
        let z2: Vec<Series> = (0..6)
            .map(|i| series(&format!("z₂,{}", i + 1), r, i, |x| x.z2[i]))
            .collect();
        panel(
            &a[1],
            "Fig. 7b — z₂ = ν − α",
            "t [s]",
            "[m/s, rad/s]",
            &z2,
            false,
        )
    })?;
    let fig8 = figure((1100, 700), 2, 1, |a| {
        let f: Vec<Series> = ["X (surge)", "Y (sway)", "Z (heave)"]
            .iter()
            .enumerate()
            .map(|(i, n)| series(n, r, i, |x| x.tau[i]))
            .collect();
        panel(
            &a[0],
            "Fig. 8a — generalised forces τ₁..₃",
            "t [s]",
            "[N]",
            &f,
            false,
        )?;
        let m: Vec<Series> = ["K (roll)", "M (pitch)", "N (yaw)"]
            .iter()
            .enumerate()
            .map(|(i, n)| series(n, r, i + 3, |x| x.tau[i + 3]))
            .collect();
        panel(
            &a[1],
            "Fig. 8b — generalised moments τ₄..₆",
            "t [s]",
            "[N·m]",
            &m,
            false,
        )
    })?;
    let mut out = vec![
        ("fig3_trajectory.svg", fig3),
        ("fig4_errors.svg", fig4),
        ("fig5_eps.svg", fig5),
        ("fig6_beta.svg", fig6),
        ("fig7_z.svg", fig7),
        ("fig8_tau.svg", fig8),
    ];
    if run.actuation == hauv_sim::Actuation::Allocation {
        out.extend(allocation_figures(run)?);
    }
    Ok(out)
}

const DOF: [&str; 6] = [
    "surge X [N]",
    "sway Y [N]",
    "heave Z [N]",
    "roll K [N·m]",
    "pitch M [N·m]",
    "yaw N [N·m]",
];

/// `allocation` mode: demanded vs achieved τ per DOF with the unmet part, and the commands
/// (jet thrusts, ε-rates).
fn allocation_figures(run: &Run) -> R<Vec<(&'static str, String)>> {
    let r = &run.log.records;
    let fig9 = figure((1100, 1000), 3, 2, |a| {
        for i in 0..6 {
            let s = vec![
                series("demanded τ_d", r, 0, |x| x.tau[i]),
                series("achieved Bu", r, 2, |x| x.tau_applied[i]),
                Series {
                    dashed: true,
                    ..series("unmet τ_d − Bu", r, 1, |x| x.unmet[i])
                },
            ];
            panel(
                &a[i],
                &format!("allocation — {}", DOF[i]),
                "t [s]",
                DOF[i],
                &s,
                false,
            )?;
        }
        Ok(())
    })?;
    let fig10 = figure((1100, 700), 2, 1, |a| {
        let names = ["stern jet", "fore lateral jet", "aft lateral jet"];
        let u: Vec<Series> = (0..3)
            .map(|j| series(names[j], r, j, |x| x.thrust[j]))
            .collect();
        panel(&a[0], "jet thrusts u", "t [s]", "[N]", &u, false)?;
        let e = vec![
            series("battery ε̇_p command [mm/s]", r, 3, |x| {
                x.eps_cmd[0] * 1e3
            }),
            series("ballast ε̇_b command [g/s]", r, 4, |x| x.eps_cmd[1] * 1e3),
        ];
        panel(&a[1], "ε-rate commands", "t [s]", "[mm/s, g/s]", &e, false)
    })?;
    Ok(vec![
        ("fig9_allocation.svg", fig9),
        ("fig10_actuators.svg", fig10),
    ])
}
