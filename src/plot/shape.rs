//! A drawing as a list of shapes in image coordinates (pixels, y down) and its SVG text; the
//! PNG is rendered from that same SVG (`png.rs`), so both images come from one drawing.

/// Where a text's x coordinate lies along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// One drawing primitive; colours are `#rrggbb`.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Rect {
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Option<&'static str>,
        stroke: Option<&'static str>,
    },
    Polygon {
        points: Vec<(f64, f64)>,
        fill: &'static str,
    },
    Polyline {
        points: Vec<(f64, f64)>,
        stroke: &'static str,
        width: f64,
        dashed: bool,
    },
    Line {
        a: (f64, f64),
        b: (f64, f64),
        stroke: &'static str,
    },
    Circle {
        centre: (f64, f64),
        r: f64,
        fill: &'static str,
    },
    /// A circle's outline, 1.5 px wide.
    Ring {
        centre: (f64, f64),
        r: f64,
        stroke: &'static str,
    },
    /// Text with its baseline at `y`; `rotate` turns it a quarter anticlockwise about (x, y).
    Text {
        x: f64,
        y: f64,
        text: String,
        size: f64,
        anchor: Anchor,
        rotate: bool,
        fill: &'static str,
    },
}

/// Text made safe for XML.
pub fn esc(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn points(p: &[(f64, f64)]) -> String {
    p.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect::<Vec<_>>().join(" ")
}

/// The SVG document of a `width` x `height` [px] drawing.
pub fn svg(width: f64, height: f64, shapes: &[Shape]) -> String {
    let mut s = format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' font-family='sans-serif' font-size='12'>\n"
    );
    for shape in shapes {
        s += &match shape {
            Shape::Rect { x, y, w, h, fill, stroke } => format!(
                "<rect x='{x}' y='{y}' width='{w}' height='{h}' fill='{}' stroke='{}'/>\n",
                fill.unwrap_or("none"),
                stroke.unwrap_or("none")
            ),
            Shape::Polygon { points: p, fill } => {
                format!("<polygon points='{}' fill='{fill}' stroke='none'/>\n", points(p))
            }
            Shape::Polyline { points: p, stroke, width, dashed } => format!(
                "<polyline points='{}' fill='none' stroke='{stroke}' stroke-width='{width}'{}/>\n",
                points(p),
                if *dashed { " stroke-dasharray='6 4'" } else { "" }
            ),
            Shape::Line { a, b, stroke } => {
                format!("<line x1='{:.1}' y1='{:.1}' x2='{:.1}' y2='{:.1}' stroke='{stroke}'/>\n", a.0, a.1, b.0, b.1)
            }
            Shape::Circle { centre, r, fill } => {
                format!("<circle cx='{:.1}' cy='{:.1}' r='{r}' fill='{fill}'/>\n", centre.0, centre.1)
            }
            Shape::Ring { centre, r, stroke } => format!(
                "<circle cx='{:.1}' cy='{:.1}' r='{r}' fill='none' stroke='{stroke}' stroke-width='1.5'/>\n",
                centre.0, centre.1
            ),
            Shape::Text { x, y, text, size, anchor, rotate, fill } => {
                let anchor = match anchor {
                    Anchor::Start => "start",
                    Anchor::Middle => "middle",
                    Anchor::End => "end",
                };
                let turn = if *rotate { format!(" transform='rotate(-90 {x:.1} {y:.1})'") } else { String::new() };
                format!(
                    "<text x='{x:.1}' y='{y:.1}' font-size='{size}' text-anchor='{anchor}' fill='{fill}'{turn}>{}</text>\n",
                    esc(text)
                )
            }
        };
    }
    s + "</svg>\n"
}
