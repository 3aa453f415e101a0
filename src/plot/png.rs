//! The PNG of a drawing: its SVG rendered by resvg, with the one typeface the binary carries
//! (Ubuntu Light, from `epaint_default_fonts`), so that a plot's text looks the same on a
//! machine without fonts installed as on a desktop.

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{self, Font, FontData, FontKey, FontResolver};

/// Every text of a plot in the carried typeface, whatever family it names.
struct CarriedFont;

impl FontResolver for CarriedFont {
    fn select_font(&self, _font: &Font) -> Option<FontKey> {
        Some(FontKey(0))
    }

    fn select_fallback(&self, _c: char, _font: &Font, _used: &[FontKey]) -> Option<FontKey> {
        // One face only: a character it lacks is left out rather than drawn from another.
        None
    }

    fn load(&self, _key: FontKey) -> Option<FontData> {
        Some(FontData::new(epaint_default_fonts::UBUNTU_LIGHT, 0))
    }
}

/// The PNG bytes of the SVG document `svg`, at one pixel per SVG unit.
pub fn render(svg: &str) -> Result<Vec<u8>, String> {
    let resolvers = usvg::Resolvers { font: &CarriedFont, ..Default::default() };
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers).map_err(|e| format!("plot: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("plot: an image of {} x {} px", size.width(), size.height()))?;
    resvg::render(&tree, Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| format!("plot: PNG encoding: {e}"))
}
