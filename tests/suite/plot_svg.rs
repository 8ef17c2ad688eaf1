//! The experiment plots as SVG documents: well-formed XML, the text a reader needs (title,
//! axis labels, legend), one drawn element per datum, contours of known fields, and every
//! robustness case of `report::plot` (each as its own regression test).

use hgsim::report::plot::*;

// ---- helpers -------------------------------------------------------------------------------

/// Parses an SVG, failing the test when it is not well-formed XML.
fn parse(svg: &str) -> roxmltree::Document<'_> {
    match roxmltree::Document::parse(svg) {
        Ok(doc) => doc,
        Err(e) => panic!("not well-formed XML: {e}\n{svg}"),
    }
}

/// The trimmed contents of every `<text>` element.
fn texts(svg: &str) -> Vec<String> {
    parse(svg)
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

fn has_text(svg: &str, wanted: &str) -> bool {
    texts(svg).iter().any(|t| t == wanted)
}

/// All text of the SVG, one space between elements (wrapped lines join up again).
fn all_text(svg: &str) -> String {
    texts(svg).join(" ")
}

/// Elements with tag `tag` whose attributes satisfy `keep`.
fn count(svg: &str, tag: &str, keep: impl Fn(&roxmltree::Node) -> bool) -> usize {
    parse(svg)
        .descendants()
        .filter(|n| n.has_tag_name(tag) && keep(n))
        .count()
}

fn attr<'a>(n: &roxmltree::Node<'a, '_>, name: &str) -> &'a str {
    n.attribute(name).unwrap_or("")
}

/// The fill of bars and boxes (the first series colour).
const BAR_FILL: &str = "#0072B2";

fn series(name: &str, points: &[(f64, f64)]) -> Series {
    Series {
        name: name.into(),
        points: points
            .iter()
            .map(|&(x, y)| Band::new(x, y, y - 0.1, y + 0.1))
            .collect(),
    }
}

fn line_chart(series: Vec<Series>) -> LineChart {
    LineChart {
        title: "η_t against μ".into(),
        x_label: "coordination factor μ".into(),
        y_label: "η_t (tasks per weighted distance)".into(),
        series,
        fit: None,
    }
}

fn bar(label: &str, mean: f64, lo: f64, hi: f64) -> Bar {
    Bar {
        label: label.into(),
        mean: Some(mean),
        lo: Some(lo),
        hi: Some(hi),
    }
}

fn bar_chart(bars: Vec<Bar>) -> BarChart {
    BarChart {
        title: "η_t by strategy".into(),
        x_label: "strategy".into(),
        y_label: "η_t (tasks per weighted distance)".into(),
        bars,
    }
}

fn box_chart(boxes: Vec<BoxStats>) -> BoxChart {
    BoxChart {
        title: "distance per agent".into(),
        x_label: "team".into(),
        y_label: "distance (cells)".into(),
        boxes,
    }
}

/// A grid over `0..nx` × `0..ny` (unit spacing, offset by `origin`) with `f(x, y)`.
fn field(
    nx: usize,
    ny: usize,
    step: f64,
    origin: f64,
    f: impl Fn(f64, f64) -> Option<f64>,
) -> (Vec<f64>, Vec<f64>, Vec<Vec<Option<f64>>>) {
    let xs: Vec<f64> = (0..nx).map(|i| origin + i as f64 * step).collect();
    let ys: Vec<f64> = (0..ny).map(|i| origin + i as f64 * step).collect();
    let z = ys
        .iter()
        .map(|&y| xs.iter().map(|&x| f(x, y)).collect())
        .collect();
    (xs, ys, z)
}

fn heat(xs: Vec<f64>, ys: Vec<f64>, values: Vec<Vec<Option<f64>>>) -> HeatMap {
    HeatMap::new(
        "η_t over μ and ρ",
        "coordination factor μ",
        "weight ρ",
        "η_t (tasks per weighted distance)",
        xs,
        ys,
        values,
    )
}

/// Cells of a heat map: every `<rect>` that is not white (the background and the boxes behind
/// contour labels are white; the colour bar and the swatch are polygons).
fn cells(svg: &str) -> usize {
    count(svg, "rect", |n| attr(n, "fill") != "#FFFFFF")
}

// ---- what every chart shows ----------------------------------------------------------------

#[test]
fn line_chart_shows_title_axes_legend_and_a_marker_per_point() {
    let chart = line_chart(vec![
        series(
            "EG",
            &[(0.0, 1.0), (0.5, 1.5), (1.0, 1.2), (1.5, 0.9), (2.0, 0.4)],
        ),
        series("nearest", &[(0.0, 0.5), (1.0, 0.7), (2.0, 0.6)]),
    ]);
    let svg = line_svg(&chart).unwrap();
    for t in [
        "η_t against μ",
        "coordination factor μ",
        "η_t (tasks per weighted distance)",
        "EG",
        "nearest",
    ] {
        assert!(has_text(&svg, t), "missing text {t:?}");
    }
    // One circle per point, and one in each legend swatch.
    assert_eq!(count(&svg, "circle", |_| true), 5 + 3 + 2);
    // One band (polygon) and one mean line per series.
    assert_eq!(count(&svg, "polygon", |_| true), 2);
}

#[test]
fn a_single_series_still_has_a_legend() {
    let svg = line_svg(&line_chart(vec![series(
        "only one",
        &[(0.0, 1.0), (1.0, 2.0)],
    )]))
    .unwrap();
    assert!(has_text(&svg, "only one"));
    assert_eq!(count(&svg, "circle", |_| true), 2 + 1);
}

#[test]
fn bar_chart_shows_its_categories_and_a_bar_each() {
    let chart = bar_chart(vec![
        bar("EG", 1.5, 1.2, 1.8),
        bar("nearest", 1.0, 0.8, 1.2),
        bar("random", 0.4, 0.3, 0.5),
    ]);
    let svg = bar_svg(&chart).unwrap();
    for t in [
        "η_t by strategy",
        "strategy",
        "η_t (tasks per weighted distance)",
        "EG",
        "nearest",
        "random",
    ] {
        assert!(has_text(&svg, t), "missing text {t:?}");
    }
    assert_eq!(count(&svg, "rect", |n| attr(n, "fill") == BAR_FILL), 3);
}

#[test]
fn box_chart_shows_its_categories_and_a_box_each() {
    let chart = box_chart(vec![
        BoxStats::from_values("hunters", &[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap(),
        BoxStats::from_values("gatherers", &[2.0, 2.5, 3.0, 6.0]).unwrap(),
    ]);
    let svg = box_svg(&chart).unwrap();
    for t in [
        "distance per agent",
        "team",
        "distance (cells)",
        "hunters",
        "gatherers",
    ] {
        assert!(has_text(&svg, t), "missing text {t:?}");
    }
    assert_eq!(count(&svg, "rect", |n| attr(n, "fill") == BAR_FILL), 2);
}

#[test]
fn heat_map_shows_a_cell_per_point_labelled_contours_and_a_colour_bar() {
    let (xs, ys, z) = field(8, 6, 1.0, 0.0, |x, y| Some(x + 2.0 * y));
    let map = heat(xs, ys, z);
    let svg = heat_svg(&map).unwrap();
    for t in [
        "η_t over μ and ρ",
        "coordination factor μ",
        "weight ρ",
        "η_t (tasks per weighted distance)",
    ] {
        assert!(has_text(&svg, t), "missing text {t:?}");
    }
    assert_eq!(cells(&svg), 8 * 6);
    assert!(!map.contours.is_empty());
    // Each level is written on the plot at least once (in the heat map's own format: whole
    // numbers here).
    for c in &map.contours {
        let label = format!("{}", c.level);
        assert!(has_text(&svg, &label), "level {label} not labelled");
    }
    // Nothing was skipped, so the legend does not mention it.
    assert!(!svg.contains("skipped"));
}

#[test]
fn user_text_is_escaped_and_non_ascii_survives() {
    let name = r#"a<b & "c" 'd' > μ η ρ ∑"#;
    let chart = LineChart {
        title: format!("title {name}"),
        x_label: "μ & ρ".into(),
        y_label: "η <1>".into(),
        series: vec![series(name, &[(0.0, 1.0)])],
        fit: None,
    };
    let svg = line_svg(&chart).unwrap();
    assert!(has_text(&svg, name));
    assert!(has_text(&svg, "μ & ρ"));
    assert!(has_text(&svg, "η <1>"));
    assert!(svg.contains("μ η ρ"), "non-ASCII kept as UTF-8");
    let bars = bar_svg(&bar_chart(vec![bar(name, 1.0, 0.5, 1.5)])).unwrap();
    assert!(texts(&bars).iter().any(|t| t.contains("a<b &")));
    let boxes = box_svg(&box_chart(vec![
        BoxStats::from_values(name, &[1.0, 2.0]).unwrap()
    ]))
    .unwrap();
    parse(&boxes);
    let mut map = heat(
        vec![0.0, 1.0],
        vec![0.0, 1.0],
        vec![vec![Some(0.0), Some(1.0)]; 2],
    );
    map.z_label = name.into();
    assert!(has_text(&heat_svg(&map).unwrap(), name));
}

#[test]
fn control_characters_do_not_break_the_xml() {
    let chart = line_chart(vec![series("bell\u{7}\u{0}tab\tnewline\n", &[(0.0, 1.0)])]);
    let svg = line_svg(&chart).unwrap();
    assert!(has_text(&svg, "bell\u{FFFD}\u{FFFD}tab newline"));
}

#[test]
fn rendering_is_deterministic() {
    let line = line_chart(vec![
        series("a", &[(0.0, 1.0), (1.0, 2.0)]),
        series("b", &[(0.0, 2.0), (1.0, 1.0)]),
    ]);
    assert_eq!(line_svg(&line).unwrap(), line_svg(&line).unwrap());
    let bars = bar_chart(vec![bar("a", 1.0, 0.5, 1.5), bar("b", 2.0, 1.5, 2.5)]);
    assert_eq!(bar_svg(&bars).unwrap(), bar_svg(&bars).unwrap());
    let boxes = box_chart(vec![BoxStats::from_values("a", &[1.0, 5.0, 2.0]).unwrap()]);
    assert_eq!(box_svg(&boxes).unwrap(), box_svg(&boxes).unwrap());
    let (xs, ys, z) = field(30, 30, 0.2, -3.0, |x, y| Some((x * x + y * y).sqrt()));
    let a = heat(xs.clone(), ys.clone(), z.clone());
    let b = heat(xs, ys, z);
    assert_eq!(a, b);
    assert_eq!(heat_svg(&a).unwrap(), heat_svg(&b).unwrap());
}

#[test]
fn charts_serialize_to_json_with_their_text_and_numbers() {
    let chart = line_chart(vec![series("EG", &[(0.0, 1.0)])]);
    let json = serde_json::to_string(&chart).unwrap();
    assert!(json.contains("coordination factor μ") && json.contains("\"EG\""));
    let back: LineChart = serde_json::from_str(&json).unwrap();
    assert_eq!(back, chart);
    let map = heat(
        vec![0.0, 1.0],
        vec![0.0, 1.0],
        vec![vec![Some(0.0), Some(2.0)]; 2],
    );
    let v: serde_json::Value = serde_json::to_value(&map).unwrap();
    // Levels over 0..2 (n = 7): every 0.25.
    assert_eq!(v["contours"][0]["level"], 0.25);
    assert_eq!(v["values"][0][1], 2.0);
}

// ---- robustness: one regression test per case ----------------------------------------------

#[test]
fn a_line_chart_without_series_or_points_says_no_data() {
    for chart in [
        line_chart(vec![]),
        line_chart(vec![Series {
            name: "empty".into(),
            points: vec![],
        }]),
    ] {
        let svg = line_svg(&chart).unwrap();
        assert!(has_text(&svg, "no data"));
        assert!(has_text(&svg, "coordination factor μ"));
    }
    let svg = line_svg(&line_chart(vec![Series {
        name: "empty".into(),
        points: vec![],
    }]))
    .unwrap();
    assert!(has_text(&svg, "empty (no data)"));
}

#[test]
fn a_single_point_gets_a_marker_and_a_whisker() {
    let svg = line_svg(&line_chart(vec![series("one", &[(3.0, 7.0)])])).unwrap();
    assert_eq!(count(&svg, "circle", |_| true), 1 + 1);
    assert!(!has_text(&svg, "no data"));
}

#[test]
fn all_equal_values_pad_the_axes() {
    // Every x and y equal: both axes have zero range.
    let chart = line_chart(vec![Series {
        name: "flat".into(),
        points: vec![Band::new(2.0, 5.0, 5.0, 5.0); 3],
    }]);
    let svg = line_svg(&chart).unwrap();
    assert_eq!(count(&svg, "circle", |_| true), 3 + 1);
    // The padded y axis runs 4.5..5.5, so its tick labels lie around 5.
    assert!(has_text(&svg, "5"));
    let bars = bar_svg(&bar_chart(vec![bar("zero", 0.0, 0.0, 0.0)])).unwrap();
    assert_eq!(count(&bars, "rect", |n| attr(n, "fill") == BAR_FILL), 1);
    let boxes = box_svg(&box_chart(vec![
        BoxStats::from_values("same", &[2.0; 4]).unwrap()
    ]))
    .unwrap();
    assert_eq!(count(&boxes, "rect", |n| attr(n, "fill") == BAR_FILL), 1);
}

#[test]
fn non_finite_values_are_skipped_and_counted_in_the_legend() {
    let mut s = series("noisy", &[(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0)]);
    s.points[1].mean = Some(f64::NAN);
    s.points[2].x = f64::INFINITY;
    s.points.push(Band {
        x: 4.0,
        mean: None,
        lo: None,
        hi: None,
    });
    let svg = line_svg(&line_chart(vec![s])).unwrap();
    assert_eq!(count(&svg, "circle", |_| true), 2 + 1);
    assert!(
        all_text(&svg).contains("noisy (3 of 5 points skipped)"),
        "{}",
        all_text(&svg)
    );
    // The skipped points break the line: two single-point runs, no band.
    assert_eq!(count(&svg, "polygon", |_| true), 0);

    let bars = bar_svg(&bar_chart(vec![
        bar("ok", 1.0, 0.5, 1.5),
        Bar {
            label: "nan".into(),
            mean: Some(f64::NAN),
            lo: None,
            hi: None,
        },
        Bar {
            label: "inf".into(),
            mean: Some(f64::INFINITY),
            lo: None,
            hi: None,
        },
    ]))
    .unwrap();
    assert_eq!(count(&bars, "rect", |n| attr(n, "fill") == BAR_FILL), 1);
    assert_eq!(texts(&bars).iter().filter(|t| *t == "no value").count(), 2);
    assert!(has_text(&bars, "nan") && has_text(&bars, "inf"));

    let nan_box = BoxStats {
        label: "nan".into(),
        n: 0,
        min: f64::NAN,
        q1: 0.0,
        median: 0.0,
        q3: 0.0,
        max: 0.0,
    };
    let boxes = box_svg(&box_chart(vec![nan_box])).unwrap();
    assert!(has_text(&boxes, "no value") && has_text(&boxes, "no data"));

    let map = heat(
        vec![0.0, 1.0],
        vec![0.0, 1.0],
        vec![
            vec![Some(f64::NAN), Some(1.0)],
            vec![Some(f64::NEG_INFINITY), Some(2.0)],
        ],
    );
    let svg = heat_svg(&map).unwrap();
    assert_eq!(cells(&svg), 4);
    assert!(all_text(&svg).contains("skipped (no value)"));
}

#[test]
fn a_missing_interval_falls_back_to_the_mean() {
    let chart = line_chart(vec![Series {
        name: "no interval".into(),
        points: vec![
            Band {
                x: 0.0,
                mean: Some(1.0),
                lo: None,
                hi: None,
            },
            Band {
                x: 1.0,
                mean: Some(2.0),
                lo: Some(1.5),
                hi: None,
            },
            Band {
                x: 2.0,
                mean: Some(3.0),
                lo: Some(f64::NAN),
                hi: Some(3.5),
            },
        ],
    }]);
    let svg = line_svg(&chart).unwrap();
    assert_eq!(count(&svg, "circle", |_| true), 3 + 1);
    let bars = bar_svg(&bar_chart(vec![Bar {
        label: "bare".into(),
        mean: Some(2.0),
        lo: None,
        hi: None,
    }]))
    .unwrap();
    assert_eq!(count(&bars, "rect", |n| attr(n, "fill") == BAR_FILL), 1);
}

#[test]
fn heat_map_skipped_cells_are_hatched_and_named_in_the_legend() {
    let (xs, ys, mut z) = field(5, 4, 1.0, 0.0, |x, y| Some(x * y));
    z[1][2] = None;
    z[3][0] = None;
    let svg = heat_svg(&heat(xs, ys, z)).unwrap();
    assert_eq!(cells(&svg), 5 * 4);
    assert_eq!(count(&svg, "rect", |n| attr(n, "fill") == "#DDDDDD"), 2);
    let text = texts(&svg).join(" ");
    assert!(
        text.contains("skipped (no value)") || text.contains("skipped (no"),
        "{text}"
    );
}

#[test]
fn negative_values_draw_below_zero() {
    let svg = bar_svg(&bar_chart(vec![
        bar("down", -2.0, -2.5, -1.5),
        bar("up", 1.0, 0.5, 1.5),
    ]))
    .unwrap();
    assert_eq!(count(&svg, "rect", |n| attr(n, "fill") == BAR_FILL), 2);
    assert!(
        texts(&svg).iter().any(|t| t.starts_with('-')),
        "a negative tick label"
    );
    let line = line_svg(&line_chart(vec![series(
        "neg",
        &[(-2.0, -5.0), (-1.0, -3.0)],
    )]))
    .unwrap();
    assert_eq!(count(&line, "circle", |_| true), 2 + 1);
    let (xs, ys, z) = field(4, 4, 1.0, -2.0, |x, y| Some(x - y - 10.0));
    let map = heat(xs, ys, z);
    assert!(map
        .contours
        .iter()
        .all(|c| c.level < -6.0 && c.level > -14.0));
    assert_eq!(cells(&heat_svg(&map).unwrap()), 16);
}

#[test]
fn degenerate_heat_maps_still_draw() {
    // All skipped.
    let map = heat(vec![0.0, 1.0], vec![0.0], vec![vec![None, None]]);
    let svg = heat_svg(&map).unwrap();
    assert!(has_text(&svg, "no data"));
    assert_eq!(cells(&svg), 2);
    // Constant.
    let map = heat(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![Some(3.0); 2]; 2]);
    assert!(map.contours.is_empty());
    assert_eq!(cells(&heat_svg(&map).unwrap()), 4);
    // One cell; no cells at all; decreasing axes.
    assert_eq!(
        cells(&heat_svg(&heat(vec![5.0], vec![0.0], vec![vec![Some(1.0)]])).unwrap()),
        1
    );
    assert!(has_text(
        &heat_svg(&heat(vec![], vec![], vec![])).unwrap(),
        "no data"
    ));
    let map = heat(
        vec![1.0, 0.5, 0.0],
        vec![2.0, 1.0],
        vec![vec![Some(1.0), Some(2.0), Some(3.0)]; 2],
    );
    assert_eq!(cells(&heat_svg(&map).unwrap()), 6);
}

#[test]
fn malformed_heat_maps_are_clear_errors() {
    let err = |map: HeatMap| heat_svg(&map).unwrap_err().to_string();
    let e = err(heat(vec![0.0, 1.0], vec![0.0], vec![vec![Some(1.0)]]));
    assert!(e.contains("row 0 has 1 entries but there are 2 xs"), "{e}");
    let e = err(heat(vec![0.0], vec![0.0, 1.0], vec![vec![Some(1.0)]]));
    assert!(e.contains("1 rows but there are 2 ys"), "{e}");
    let e = err(heat(vec![0.0, 0.0], vec![0.0], vec![vec![Some(1.0); 2]]));
    assert!(
        e.contains("strictly increasing or strictly decreasing"),
        "{e}"
    );
    let e = err(heat(vec![f64::NAN], vec![0.0], vec![vec![Some(1.0)]]));
    assert!(e.contains("non-finite"), "{e}");
    let big: Vec<f64> = (0..300).map(f64::from).collect();
    let e = err(HeatMap {
        title: "big".into(),
        x_label: String::new(),
        y_label: String::new(),
        z_label: String::new(),
        xs: big.clone(),
        ys: big,
        values: Vec::new(),
        contours: Vec::new(),
        optimum: None,
    });
    assert!(e.contains("more than the 65536"), "{e}");
}

#[test]
fn unordered_box_statistics_are_an_error() {
    let b = BoxStats {
        label: "bad".into(),
        n: 3,
        min: 0.0,
        q1: 2.0,
        median: 1.0,
        q3: 3.0,
        max: 4.0,
    };
    let e = box_svg(&box_chart(vec![b])).unwrap_err().to_string();
    assert!(e.contains("box \"bad\" is not ordered"), "{e}");
}

/// Markers of a line chart: circles (series 1–7), 6 × 6 squares (8–14), triangles (15–21).
fn markers(svg: &str) -> usize {
    count(svg, "circle", |_| true)
        + count(svg, "rect", |n| {
            attr(n, "width") == "6" && attr(n, "height") == "6"
        })
        + count(svg, "polygon", |n| {
            attr(n, "points")
                .split(' ')
                .filter(|p| !p.is_empty())
                .count()
                == 3
        })
}

#[test]
fn many_series_and_long_labels_stay_well_formed() {
    let many = |k: usize| -> Vec<Series> {
        (0..k)
            .map(|i| {
                series(
                    &format!("series number {i} with a long name"),
                    &[(0.0, i as f64), (1.0, i as f64 + 1.0)],
                )
            })
            .collect()
    };
    // 20 series fit when each name takes one shorter line; every one is in the legend.
    let svg = line_svg(&line_chart(many(20))).unwrap();
    assert_eq!(markers(&svg), 20 * 2 + 20);
    assert!(
        has_text(&svg, "series number 19 with a long name")
            || all_text(&svg).contains("series number 19")
    );
    // 40 do not: the legend lists what fits and says how many it leaves out.
    let svg = line_svg(&line_chart(many(40))).unwrap();
    let text = all_text(&svg);
    let listed = (0..40)
        .filter(|i| text.contains(&format!("series number {i} ")))
        .count();
    assert!(
        text.contains(&format!("… and {} more series", 40 - listed)),
        "{text}"
    );
    assert_eq!(markers(&svg), 40 * 2 + listed);
    // Every marker of the plot lies on the canvas.
    for n in parse(&svg)
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
    {
        let cy: i32 = attr(&n, "cy").parse().unwrap();
        assert!((0..560).contains(&cy));
    }
    let bars: Vec<Bar> = (0..12)
        .map(|i| {
            bar(
                &"a very long category label ".repeat(3 + i % 2),
                1.0,
                0.5,
                1.5,
            )
        })
        .collect();
    let svg = bar_svg(&bar_chart(bars)).unwrap();
    assert_eq!(count(&svg, "rect", |n| attr(n, "fill") == BAR_FILL), 12);
}

// ---- contours of known fields --------------------------------------------------------------

#[test]
fn contours_of_a_plane_are_vertical_lines() {
    // z = x: the contour at c is the line x = c across the whole y range.
    let (xs, ys, z) = field(11, 7, 0.5, 0.0, |x, _| Some(x));
    for c in [0.25, 1.0, 2.2, 4.75] {
        let found = &contours(&xs, &ys, &z, &[c])[0];
        assert_eq!(found.level, c);
        assert!(!found.segments.is_empty());
        let mut length = 0.0;
        for [(x0, y0), (x1, y1)] in &found.segments {
            assert!(
                (x0 - c).abs() < 1e-12 && (x1 - c).abs() < 1e-12,
                "segment off x = {c}"
            );
            length += (y1 - y0).abs();
        }
        assert!(
            (length - 3.0).abs() < 1e-9,
            "covers y from 0 to 3, got {length}"
        );
    }
}

#[test]
fn contours_of_a_cone_lie_on_circles() {
    // z = distance from the origin, sampled every 0.25 on [-5, 5]².
    let (xs, ys, z) = field(41, 41, 0.25, -5.0, |x, y| Some((x * x + y * y).sqrt()));
    for r in [1.3, 2.0, 3.7] {
        let found = &contours(&xs, &ys, &z, &[r])[0];
        assert!(found.segments.len() > 8);
        for seg in &found.segments {
            for &(x, y) in seg {
                let d = (x * x + y * y).sqrt();
                // Linear interpolation of a curved field: off by at most h²/(8r)-ish.
                assert!(
                    (d - r).abs() < 0.02,
                    "point ({x}, {y}) at distance {d}, not {r}"
                );
            }
        }
        // The segments go round: their total length is close to the circumference.
        let length: f64 = found
            .segments
            .iter()
            .map(|[(a, b), (c, d)]| ((c - a).powi(2) + (d - b).powi(2)).sqrt())
            .sum();
        let circumference = 2.0 * std::f64::consts::PI * r;
        assert!(
            (length - circumference).abs() / circumference < 0.02,
            "{length} vs {circumference}"
        );
    }
}

#[test]
fn levels_outside_the_range_give_no_segments() {
    let (xs, ys, z) = field(5, 5, 1.0, 0.0, |x, y| Some(x + y));
    let found = contours(&xs, &ys, &z, &[-1.0, 8.5, 100.0, f64::NAN, f64::INFINITY]);
    assert_eq!(found.len(), 5);
    assert!(found.iter().all(|c| c.segments.is_empty()));
}

#[test]
fn cells_with_a_missing_corner_give_no_segments() {
    // z = x with the point (2, 2) missing: no segment may enter the four cells around it.
    let (xs, ys, mut z) = field(5, 5, 1.0, 0.0, |x, _| Some(x));
    z[2][2] = None;
    for c in [1.5, 2.5] {
        let found = &contours(&xs, &ys, &z, &[c])[0];
        // Without the hole the line x = c crosses 4 cells; two of them touch (2, 2).
        assert_eq!(found.segments.len(), 2, "level {c}");
        for [(_, y0), (_, y1)] in &found.segments {
            let mid = (y0 + y1) / 2.0;
            assert!(
                !(1.0..=3.0).contains(&mid),
                "segment at y {mid} in a cell next to the hole"
            );
        }
    }
    let none = vec![vec![None; 5]; 5];
    assert!(contours(&xs, &ys, &none, &[0.5])[0].segments.is_empty());
    // Rows missing from the values count as None.
    assert!(contours(&xs, &ys, &z[..1], &[1.5])[0].segments.is_empty());
}

// ---- box statistics and levels -------------------------------------------------------------

#[test]
fn box_quantiles_match_hand_computation() {
    // Sorted: 1 1 2 3 4 5 6 9 (n = 8, h = 7p): q1 at h = 1.75 → 1 + 0.75·1; median at 3.5 →
    // 3 + 0.5·1; q3 at 5.25 → 5 + 0.25·1.
    let b = BoxStats::from_values("pi", &[3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0]).unwrap();
    assert_eq!(b.n, 8);
    assert_eq!(
        (b.min, b.q1, b.median, b.q3, b.max),
        (1.0, 1.75, 3.5, 5.25, 9.0)
    );
    let neg = BoxStats::from_values("neg", &[-4.0, -1.0, -3.0]).unwrap();
    assert_eq!(
        (neg.min, neg.q1, neg.median, neg.q3, neg.max),
        (-4.0, -3.5, -3.0, -2.0, -1.0)
    );
}

#[test]
fn nice_levels_are_round_and_strictly_inside() {
    assert_eq!(nice_levels(0.0, 10.0, 7), vec![2.0, 4.0, 6.0, 8.0]);
    assert_eq!(nice_levels(0.13, 0.87, 5), vec![0.2, 0.4, 0.6, 0.8]);
    assert_eq!(nice_levels(-3.0, 3.0, 8), vec![-2.0, -1.0, 0.0, 1.0, 2.0]);
    assert_eq!(nice_levels(1.0, 2.0, 8), vec![1.2, 1.4, 1.6, 1.8]);
    assert!(nice_levels(1.0, 1.0, 5).is_empty());
    assert!(nice_levels(2.0, 1.0, 5).is_empty());
    assert!(nice_levels(0.0, 1.0, 0).is_empty());
    assert!(nice_levels(f64::NAN, 1.0, 5).is_empty());
    assert!(nice_levels(0.0, f64::INFINITY, 5).is_empty());
    assert!(nice_levels(-f64::MAX, f64::MAX, 5).is_empty());
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn nice_levels_properties(
            min in -1e6f64..1e6,
            width_exp in -6.0f64..6.0,
            n in 1usize..12,
        ) {
            let max = min + 10f64.powf(width_exp);
            prop_assume!(max > min);
            let levels = nice_levels(min, max, n);
            prop_assert!(!levels.is_empty() && levels.len() <= n, "{} levels for n = {n}", levels.len());
            // At least about half of what was asked for (steps grow by at most ×2.5 → ×2).
            prop_assert!(levels.len() + 1 >= n / 2, "only {} levels for n = {n}", levels.len());
            prop_assert!(levels.iter().all(|&v| v > min && v < max));
            prop_assert!(levels.windows(2).all(|w| w[0] < w[1]));
            // Equally spaced by a step of 1, 2, 2.5 or 5 × 10^k, and every level a multiple of it.
            if levels.len() >= 2 {
                let step = levels[1] - levels[0];
                // Far from zero, levels carry the rounding of their magnitude.
                let tol = 1e-9 + 8.0 * f64::EPSILON * min.abs().max(max.abs()) / step;
                let mantissa = step / 10f64.powf(step.log10().floor());
                prop_assert!(
                    [1.0, 2.0, 2.5, 5.0, 10.0].iter().any(|m| (mantissa - m).abs() < tol * 10.0),
                    "step {step}"
                );
                for &v in &levels {
                    let k = v / step;
                    prop_assert!((k - k.round()).abs() < tol * k.abs().max(1.0), "{v} is not a multiple of {step}");
                }
            }
        }
    }
}

// ---- size and speed ------------------------------------------------------------------------

#[test]
fn a_136_by_136_heat_map_stays_small_and_fast() {
    let n = 136;
    let (xs, ys, z) = field(n, n, 1.0 / 135.0, 0.0, |x, y| {
        Some((x * 3.0).sin() * y + (y - 0.5).powi(2))
    });
    let start = std::time::Instant::now();
    let map = heat(xs, ys, z);
    let svg = heat_svg(&map).unwrap();
    let took = start.elapsed();
    eprintln!("136 × 136 heat map: {} bytes in {took:?}", svg.len());
    assert!(svg.len() < 3_000_000, "{} bytes", svg.len());
    assert_eq!(cells(&svg), n * n);
    // Generous: a debug build on a slow machine; release takes milliseconds.
    assert!(took.as_secs_f64() < 5.0, "{took:?}");
}

#[test]
fn extreme_magnitudes_do_not_panic() {
    for (a, b) in [
        (-f64::MAX, f64::MAX),
        (0.0, 5e-324),
        (1e300, 1e300 * (1.0 + 1e-15)),
        (-1e-320, 1e-320),
    ] {
        let line = line_chart(vec![Series {
            name: "extreme".into(),
            points: vec![Band::new(a, a, a, b), Band::new(b, b, a, b)],
        }]);
        parse(&line_svg(&line).unwrap());
        parse(&bar_svg(&bar_chart(vec![bar("a", a, a, b), bar("b", b, a, b)])).unwrap());
        let boxes = box_chart(vec![BoxStats::from_values("ab", &[a, b]).unwrap()]);
        parse(&box_svg(&boxes).unwrap());
        let map = heat(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![Some(a), Some(b)], vec![Some(b), Some(a)]],
        );
        parse(&heat_svg(&map).unwrap());
        // Extreme axes: edges that overflow are an error, not a panic.
        let wide = heat(vec![a, b], vec![0.0], vec![vec![Some(1.0), Some(2.0)]]);
        if let Ok(svg) = heat_svg(&wide) {
            parse(&svg);
        }
    }
}
