//! Every figure saltus draws (the flume report, the channel validation, the accuracy front, the
//! benches' plots): charts laid out once as shapes, written as SVG and rendered from that SVG to
//! PNG by resvg.

pub mod chart;
pub mod png;
pub mod shape;

pub use chart::{Axis, Chart, Corner, Frame, Marker, Point, Scale, Series};
pub use shape::{Anchor, Shape};

/// Size of one chart [px].
pub const WIDTH: f64 = 560.0;
pub const HEIGHT: f64 = 400.0;

/// A drawing of `width` x `height` px on a white ground.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub width: f64,
    pub height: f64,
    pub shapes: Vec<Shape>,
}

impl Figure {
    /// One chart of the standard size.
    pub fn of(chart: &Chart) -> Figure {
        Figure::row(&[chart])
    }

    /// Charts of the standard size side by side.
    pub fn row(charts: &[&Chart]) -> Figure {
        let width = WIDTH * charts.len() as f64;
        let mut shapes = vec![Shape::Rect { x: 0.0, y: 0.0, w: width, h: HEIGHT, fill: Some("#ffffff"), stroke: None }];
        for (i, c) in charts.iter().enumerate() {
            shapes.extend(c.shapes(Frame { x: WIDTH * i as f64, y: 0.0, w: WIDTH, h: HEIGHT }));
        }
        Figure { width, height: HEIGHT, shapes }
    }

    pub fn svg(&self) -> String {
        shape::svg(self.width, self.height, &self.shapes)
    }

    /// The PNG bytes, rendered from the SVG.
    pub fn png(&self) -> Result<Vec<u8>, String> {
        png::render(&self.svg())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use resvg::tiny_skia::Pixmap;

    /// Pixels of `p` darker than mid-grey in rows `y0..y1`.
    fn dark(p: &Pixmap, y0: u32, y1: u32) -> usize {
        (y0..y1)
            .flat_map(|y| (0..p.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                p.pixel(x, y).is_some_and(|c| u32::from(c.red()) + u32::from(c.green()) + u32::from(c.blue()) < 3 * 128)
            })
            .count()
    }

    #[test]
    fn the_png_has_the_figures_size_and_its_text_drawn_in_the_carried_typeface() {
        let chart = |title: &str| Chart::new(title, Axis::linear("x"), Axis::linear("y"));
        let titled = Pixmap::decode_png(&Figure::of(&chart("Saltation height")).png().unwrap()).unwrap();
        let bare = Pixmap::decode_png(&Figure::of(&chart("")).png().unwrap()).unwrap();
        assert_eq!((titled.width(), titled.height()), (WIDTH as u32, HEIGHT as u32));
        // The title's band (above the plot area) is white but for the title's glyphs.
        assert_eq!(dark(&bare, 0, 30), 0);
        assert!(dark(&titled, 0, 30) > 50, "{} dark pixels in the title band", dark(&titled, 0, 30));
        let two = Figure::row(&[&chart("a"), &chart("b")]);
        assert_eq!(two.width, 2.0 * WIDTH);
    }

    #[test]
    fn the_svg_is_well_formed_with_its_labels_escaped() {
        let chart = Chart::new("A & B", Axis::linear("x"), Axis::linear("y"))
            .with(Series::measured("s<1>", [(1.0, 2.0, 0.1)]))
            .curve("fit & band", |x| x, Some(2.0));
        let svg = Figure::of(&chart).svg();
        assert!(
            svg.contains("A &amp; B")
                && svg.contains("fit &amp; band (shaded: factor 2)")
                && svg.contains("s&lt;1&gt;")
        );
        assert!(!svg.contains(" & ") && svg.ends_with("</svg>\n"));
        assert!(Figure::of(&chart).png().is_ok(), "resvg parses it");
    }
}
