//! The report's plots as PNG, drawn by saltus itself so that a report needs no external
//! converter: the plot's shapes (the same that make its SVG) rasterised with antialiased lines
//! and discs, text in a built-in stroke font, and written as an 8-bit RGB PNG (zlib stream of
//! fixed-Huffman deflate blocks with run matches: plots are mostly flat colour).

use super::plot::{Anchor, Shape};

/// Stroke font on a 4 x 8 grid: caps from y = 0 to the baseline at y = 6, descenders to 8.
/// Each glyph is polylines separated by `;`, points `x,y`.
fn glyph(c: char) -> &'static str {
    match c {
        '0' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0;4,1 0,5",
        '1' => "1,1 2,0 2,6;1,6 3,6",
        '2' => "0,1 1,0 3,0 4,1 4,2 0,6 4,6",
        '3' => "0,0 4,0 2,2 3,2 4,3 4,5 3,6 1,6 0,5",
        '4' => "3,6 3,0 0,4 4,4",
        '5' => "4,0 0,0 0,2 3,2 4,3 4,5 3,6 0,6",
        '6' => "4,0 1,0 0,1 0,5 1,6 3,6 4,5 4,4 3,3 0,3",
        '7' => "0,0 4,0 1,6",
        '8' => "1,0 3,0 4,1 4,2 3,3 1,3 0,4 0,5 1,6 3,6 4,5 4,4 3,3;1,3 0,2 0,1 1,0",
        '9' => "4,3 1,3 0,2 0,1 1,0 3,0 4,1 4,5 3,6 0,6",
        'A' => "0,6 0,2 2,0 4,2 4,6;0,4 4,4",
        'B' => "0,0 0,6 3,6 4,5 4,4 3,3 0,3;0,0 3,0 4,1 4,2 3,3",
        'C' => "4,0 1,0 0,1 0,5 1,6 4,6",
        'D' => "0,0 0,6 3,6 4,5 4,1 3,0 0,0",
        'E' => "4,0 0,0 0,6 4,6;0,3 3,3",
        'F' => "4,0 0,0 0,6;0,3 3,3",
        'G' => "4,1 3,0 1,0 0,1 0,5 1,6 3,6 4,5 4,3 2,3",
        'H' => "0,0 0,6;4,0 4,6;0,3 4,3",
        'I' => "1,0 3,0;2,0 2,6;1,6 3,6",
        'J' => "4,0 4,5 3,6 1,6 0,5",
        'K' => "0,0 0,6;4,0 0,4;1,3 4,6",
        'L' => "0,0 0,6 4,6",
        'M' => "0,6 0,0 2,3 4,0 4,6",
        'N' => "0,6 0,0 4,6 4,0",
        'O' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0",
        'P' => "0,6 0,0 3,0 4,1 4,2 3,3 0,3",
        'Q' => "1,0 3,0 4,1 4,5 3,6 1,6 0,5 0,1 1,0;2,4 4,6",
        'R' => "0,6 0,0 3,0 4,1 4,2 3,3 0,3;2,3 4,6",
        'S' => "4,1 3,0 1,0 0,1 0,2 1,3 3,3 4,4 4,5 3,6 1,6 0,5",
        'T' => "0,0 4,0;2,0 2,6",
        'U' => "0,0 0,5 1,6 3,6 4,5 4,0",
        'V' => "0,0 2,6 4,0",
        'W' => "0,0 1,6 2,3 3,6 4,0",
        'X' => "0,0 4,6;4,0 0,6",
        'Y' => "0,0 2,3 4,0;2,3 2,6",
        'Z' => "0,0 4,0 0,6 4,6",
        'a' => "1,2 3,2 4,3 4,6;4,4 1,4 0,5 1,6 4,6",
        'b' => "0,0 0,6 3,6 4,5 4,3 3,2 0,2",
        'c' => "4,2 1,2 0,3 0,5 1,6 4,6",
        'd' => "4,0 4,6 1,6 0,5 0,3 1,2 4,2",
        'e' => "0,4 4,4 4,3 3,2 1,2 0,3 0,5 1,6 4,6",
        'f' => "4,0 3,0 2,1 2,6;0,2 4,2",
        'g' => "4,2 4,7 3,8 0,8;4,2 1,2 0,3 0,5 1,6 4,6",
        'h' => "0,0 0,6;0,2 3,2 4,3 4,6",
        'i' => "2,2 2,6;2,0.4 2,1",
        'j' => "3,2 3,7 2,8 1,8;3,0.4 3,1",
        'k' => "0,0 0,6;4,2 0,4 4,6",
        'l' => "1,0 2,0 2,6",
        'm' => "0,6 0,2;0,3 1,2 2,3 2,6;2,3 3,2 4,3 4,6",
        'n' => "0,2 0,6;0,3 1,2 3,2 4,3 4,6",
        'o' => "1,2 3,2 4,3 4,5 3,6 1,6 0,5 0,3 1,2",
        'p' => "0,2 0,8;0,2 3,2 4,3 4,5 3,6 0,6",
        'q' => "4,2 4,8;4,2 1,2 0,3 0,5 1,6 4,6",
        'r' => "0,2 0,6;0,3 1,2 4,2",
        's' => "4,2 1,2 0,3 1,4 3,4 4,5 3,6 0,6",
        't' => "2,0 2,5 3,6 4,6;0,2 4,2",
        'u' => "0,2 0,5 1,6 4,6;4,2 4,6",
        'ü' => "0,2 0,5 1,6 4,6;4,2 4,6;1,0.4 1,1;3,0.4 3,1",
        'v' => "0,2 2,6 4,2",
        'w' => "0,2 1,6 2,4 3,6 4,2",
        'x' => "0,2 4,6;4,2 0,6",
        'y' => "0,2 2,6;4,2 1,8",
        'z' => "0,2 4,2 0,6 4,6",
        ' ' => "",
        '.' => "2,5.4 2,6",
        ',' => "2,5.4 1.4,7",
        '-' => "1,4 3,4",
        '+' => "0,4 4,4;2,2 2,6",
        '*' => "2,1 2,5;0.3,2 3.7,4;3.7,2 0.3,4",
        '/' => "3.5,0 0.5,6",
        '(' => "3,0 1.5,1.5 1.5,4.5 3,6",
        ')' => "1,0 2.5,1.5 2.5,4.5 1,6",
        '=' => "0,3 4,3;0,5 4,5",
        '_' => "0,7 4,7",
        ':' => "2,2 2,2.6;2,5.4 2,6",
        '&' => "4,6 1,2 1,1 2,0 3,1 3,2 0,4 0,5 1,6 2,6 4,4",
        '\'' => "2,0 2,1.5",
        '^' => "1,2 2,0 3,2",
        '%' => "0,6 4,0;0,0 1,0 1,1 0,1 0,0;3,5 4,5 4,6 3,6 3,5",
        '<' => "4,1 0,3.5 4,6",
        '>' => "0,1 4,3.5 0,6",
        '[' => "3,0 1,0 1,6 3,6",
        ']' => "1,0 3,0 3,6 1,6",
        '±' => "0,3 4,3;2,1 2,5;0,6 4,6",
        '²' => "1,0.5 2,0 3,0.5 3,1 1,2.5 3,2.5",
        _ => "0,0 4,0 4,6 0,6 0,0",
    }
}

/// Glyph advance in grid units.
const ADVANCE: f64 = 6.0;

fn polylines(c: char) -> impl Iterator<Item = Vec<(f64, f64)>> {
    glyph(c).split(';').filter(|s| !s.is_empty()).map(|stroke| {
        stroke
            .split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').expect("glyph point");
                (x.parse().expect("glyph x"), y.parse().expect("glyph y"))
            })
            .collect()
    })
}

/// Width [px] of `text` at font size `size` [px].
fn text_width(text: &str, size: f64) -> f64 {
    let n = text.chars().count() as f64;
    (n * ADVANCE - 2.0).max(0.0) * size / 8.0
}

/// An RGB image being drawn.
pub struct Canvas {
    pub width: usize,
    pub height: usize,
    rgb: Vec<f64>,
}

fn colour(hex: &str) -> [f64; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap_or(0);
    [(v >> 16) & 255, (v >> 8) & 255, v & 255].map(|c| c as f64)
}

impl Canvas {
    pub fn new(width: usize, height: usize) -> Canvas {
        Canvas { width, height, rgb: vec![255.0; width * height * 3] }
    }

    /// Blends `c` into pixel (x, y) with coverage `a` in [0, 1].
    fn blend(&mut self, x: i64, y: i64, c: [f64; 3], a: f64) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 || a <= 0.0 {
            return;
        }
        let i = 3 * (y as usize * self.width + x as usize);
        for k in 0..3 {
            self.rgb[i + k] += (c[k] - self.rgb[i + k]) * a.min(1.0);
        }
    }

    /// Every pixel whose centre lies within `pad` of the box (x0, y0)–(x1, y1), with its centre.
    fn pixels(&self, x0: f64, y0: f64, x1: f64, y1: f64, pad: f64) -> impl Iterator<Item = (i64, i64, f64, f64)> {
        let (xa, xb) = ((x0.min(x1) - pad).floor() as i64, (x0.max(x1) + pad).ceil() as i64);
        let (ya, yb) = ((y0.min(y1) - pad).floor() as i64, (y0.max(y1) + pad).ceil() as i64);
        let (w, h) = (self.width as i64, self.height as i64);
        (ya.max(0)..=yb.min(h - 1))
            .flat_map(move |y| (xa.max(0)..=xb.min(w - 1)).map(move |x| (x, y, x as f64 + 0.5, y as f64 + 0.5)))
    }

    /// A segment of `width` [px], antialiased by the distance of each pixel centre to it.
    pub fn segment(&mut self, a: (f64, f64), b: (f64, f64), width: f64, c: [f64; 3]) {
        let hw = 0.5 * width;
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let px: Vec<_> = self.pixels(a.0, a.1, b.0, b.1, hw + 1.0).collect();
        for (x, y, cx, cy) in px {
            let t = if len2 > 0.0 { (((cx - a.0) * dx + (cy - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let d = ((cx - a.0 - t * dx).powi(2) + (cy - a.1 - t * dy).powi(2)).sqrt();
            self.blend(x, y, c, (hw + 0.5 - d).clamp(0.0, 1.0));
        }
    }

    pub fn disc(&mut self, centre: (f64, f64), r: f64, c: [f64; 3]) {
        let px: Vec<_> = self.pixels(centre.0, centre.1, centre.0, centre.1, r + 1.0).collect();
        for (x, y, cx, cy) in px {
            let d = ((cx - centre.0).powi(2) + (cy - centre.1).powi(2)).sqrt();
            self.blend(x, y, c, (r + 0.5 - d).clamp(0.0, 1.0));
        }
    }

    /// Fills a polygon (even-odd rule, pixel centres).
    pub fn fill(&mut self, points: &[(f64, f64)], c: [f64; 3]) {
        if points.len() < 3 {
            return;
        }
        let (ya, yb) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
        for y in (ya.floor().max(0.0) as i64)..=(yb.ceil().min(self.height as f64 - 1.0) as i64) {
            let cy = y as f64 + 0.5;
            let mut xs: Vec<f64> = Vec::new();
            for (i, p) in points.iter().enumerate() {
                let q = points[(i + 1) % points.len()];
                if (p.1 <= cy) != (q.1 <= cy) {
                    xs.push(p.0 + (cy - p.1) / (q.1 - p.1) * (q.0 - p.0));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks(2) {
                if let [a, b] = pair {
                    for x in (a - 0.5).ceil() as i64..=((b - 0.5).floor() as i64) {
                        self.blend(x, y, c, 1.0);
                    }
                }
            }
        }
    }

    /// `text` with its baseline at y, anchored at x; turned a quarter anticlockwise about
    /// (x, y) when `rotate`.
    pub fn text(&mut self, x: f64, y: f64, text: &str, size: f64, anchor: Anchor, rotate: bool, c: [f64; 3]) {
        let s = size / 8.0;
        let w = text_width(text, size);
        let start = match anchor {
            Anchor::Start => 0.0,
            Anchor::Middle => -0.5 * w,
            Anchor::End => -w,
        };
        let place = |(gx, gy): (f64, f64), k: usize| {
            let (u, v) = (start + (k as f64 * ADVANCE + gx) * s, (gy - 6.0) * s);
            if rotate { (x + v, y - u) } else { (x + u, y + v) }
        };
        for (k, ch) in text.chars().enumerate() {
            for line in polylines(ch) {
                for pair in line.windows(2) {
                    self.segment(place(pair[0], k), place(pair[1], k), 1.1 * s.max(1.0), c);
                }
            }
        }
    }

    pub fn draw(&mut self, shape: &Shape) {
        match shape {
            Shape::Rect { x, y, w, h, fill, stroke } => {
                if let Some(f) = fill {
                    self.fill(&[(*x, *y), (x + w, *y), (x + w, y + h), (*x, y + h)], colour(f));
                }
                if let Some(st) = stroke {
                    let p = [(*x, *y), (x + w, *y), (x + w, y + h), (*x, y + h), (*x, *y)];
                    for pair in p.windows(2) {
                        self.segment(pair[0], pair[1], 1.0, colour(st));
                    }
                }
            }
            Shape::Polygon { points, fill } => self.fill(points, colour(fill)),
            Shape::Polyline { points, stroke, width, dashed } => {
                let c = colour(stroke);
                if *dashed {
                    for (a, b) in dashes(points, 6.0, 4.0) {
                        self.segment(a, b, *width, c);
                    }
                } else {
                    for pair in points.windows(2) {
                        self.segment(pair[0], pair[1], *width, c);
                    }
                }
            }
            Shape::Line { a, b, stroke } => self.segment(*a, *b, 1.0, colour(stroke)),
            Shape::Circle { centre, r, fill } => self.disc(*centre, *r, colour(fill)),
            Shape::Text { x, y, text, size, anchor, rotate, fill } => {
                self.text(*x, *y, text, *size, *anchor, *rotate, colour(fill))
            }
        }
    }

    /// The image as PNG bytes.
    pub fn png(&self) -> Vec<u8> {
        let mut raw = Vec::with_capacity(self.height * (1 + 3 * self.width));
        for row in self.rgb.chunks(3 * self.width) {
            raw.push(0); // filter: none
            raw.extend(row.iter().map(|v| v.round().clamp(0.0, 255.0) as u8));
        }
        let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
        let mut ihdr = Vec::new();
        ihdr.extend((self.width as u32).to_be_bytes());
        ihdr.extend((self.height as u32).to_be_bytes());
        ihdr.extend([8, 2, 0, 0, 0]); // 8-bit RGB, deflate, adaptive filters, no interlace
        chunk(&mut out, b"IHDR", &ihdr);
        chunk(&mut out, b"IDAT", &zlib(&raw, 1 + 3 * self.width));
        chunk(&mut out, b"IEND", &[]);
        out
    }
}

/// The dashes (on, off lengths [px]) along a polyline.
fn dashes(points: &[(f64, f64)], on: f64, off: f64) -> Vec<((f64, f64), (f64, f64))> {
    let mut out = Vec::new();
    let mut phase = 0.0; // distance into the current on+off period
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let at = |t: f64| (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
        let mut t = 0.0;
        while t < len {
            let (in_on, left) = if phase < on { (true, on - phase) } else { (false, on + off - phase) };
            let step = left.min(len - t);
            if in_on {
                out.push((at(t), at(t + step)));
            }
            t += step;
            phase = (phase + step) % (on + off);
        }
    }
    out
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
        }
    }
    !c
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend((data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend(kind);
    out.extend(data);
    let crc = crc32(&out[start..]);
    out.extend(crc.to_be_bytes());
}

/// Bits written least significant first, as deflate packs them.
struct Bits {
    out: Vec<u8>,
    acc: u64,
    n: u32,
}

impl Bits {
    fn put(&mut self, value: u32, count: u32) {
        self.acc |= (value as u64) << self.n;
        self.n += count;
        while self.n >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.n -= 8;
        }
    }

    /// A Huffman code, which deflate stores most significant bit first.
    fn code(&mut self, code: u32, len: u32) {
        self.put(code.reverse_bits() >> (32 - len), len);
    }

    fn finish(mut self) -> Vec<u8> {
        if self.n > 0 {
            self.out.push(self.acc as u8);
        }
        self.out
    }
}

/// The fixed literal/length code of deflate (RFC 1951, 3.2.6).
fn literal(bits: &mut Bits, v: u32) {
    match v {
        0..=143 => bits.code(0x30 + v, 8),
        144..=255 => bits.code(0x190 + v - 144, 9),
        256..=279 => bits.code(v - 256, 7),
        _ => bits.code(0xc0 + v - 280, 8),
    }
}

/// A match of `len` (3–258) bytes at `dist` (1–32768) back, in the fixed code.
fn matched(bits: &mut Bits, len: u32, dist: u32) {
    const LEN_BASE: [u32; 29] = [
        3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227,
        258,
    ];
    const LEN_EXTRA: [u32; 29] =
        [0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0];
    const DIST_BASE: [u32; 30] = [
        1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097,
        6145, 8193, 12289, 16385, 24577,
    ];
    const DIST_EXTRA: [u32; 30] =
        [0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13];
    let li = LEN_BASE.iter().rposition(|&b| b <= len).expect("length >= 3");
    literal(bits, 257 + li as u32);
    bits.put(len - LEN_BASE[li], LEN_EXTRA[li]);
    let di = DIST_BASE.iter().rposition(|&b| b <= dist).expect("distance >= 1");
    bits.code(di as u32, 5);
    bits.put(dist - DIST_BASE[di], DIST_EXTRA[di]);
}

/// A zlib stream of `data`, one fixed-Huffman block, with matches only at distance 3 (the
/// previous pixel) and `stride` (the row above): what flat-coloured plots repeat.
fn zlib(data: &[u8], stride: usize) -> Vec<u8> {
    let mut bits = Bits { out: vec![0x78, 0x01], acc: 0, n: 0 };
    bits.put(1, 1); // last block
    bits.put(1, 2); // fixed Huffman codes
    let run = |i: usize, dist: usize| {
        if i < dist || dist > 32768 {
            return 0;
        }
        let mut n = 0;
        while i + n < data.len() && n < 258 && data[i + n] == data[i + n - dist] {
            n += 1;
        }
        n
    };
    let mut i = 0;
    while i < data.len() {
        let (a, b) = (run(i, 3), run(i, stride));
        let (len, dist) = if b >= a { (b, stride) } else { (a, 3) };
        if len >= 3 {
            matched(&mut bits, len as u32, dist as u32);
            i += len;
        } else {
            literal(&mut bits, data[i] as u32);
            i += 1;
        }
    }
    literal(&mut bits, 256);
    let mut out = bits.finish();
    let (mut s1, mut s2) = (1u32, 0u32);
    for &b in data {
        s1 = (s1 + b as u32) % 65521;
        s2 = (s2 + s1) % 65521;
    }
    out.extend(((s2 << 16) | s1).to_be_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inflates a zlib stream of stored or fixed-Huffman blocks: an independent reading of what
    /// `zlib` wrote.
    fn inflate(z: &[u8]) -> Vec<u8> {
        assert_eq!(z[0], 0x78);
        let data = &z[2..z.len() - 4];
        let mut pos = 0usize; // bit position
        let mut bit = |n: u32| {
            let mut v = 0u32;
            for k in 0..n {
                v |= (((data[pos / 8] >> (pos % 8)) & 1) as u32) << k;
                pos += 1;
            }
            v
        };
        let mut out: Vec<u8> = Vec::new();
        loop {
            let last = bit(1);
            assert_eq!(bit(2), 1, "fixed Huffman block");
            loop {
                // Read the fixed code MSB first.
                let mut code = 0u32;
                let mut len = 0;
                let sym = loop {
                    code = (code << 1) | bit(1);
                    len += 1;
                    match (len, code) {
                        (7, 0..=23) => break 256 + code,
                        (8, 0x30..=0xbf) => break code - 0x30,
                        (8, 0xc0..=0xc7) => break 280 + code - 0xc0,
                        (9, 0x190..=0x1ff) => break 144 + code - 0x190,
                        _ => assert!(len < 9, "bad code"),
                    }
                };
                if sym < 256 {
                    out.push(sym as u8);
                } else if sym == 256 {
                    break;
                } else {
                    let base = [
                        3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115, 131,
                        163, 195, 227, 258,
                    ];
                    let extra = [0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0];
                    let i = (sym - 257) as usize;
                    let len = base[i] + bit(extra[i]);
                    let mut d = 0;
                    for _ in 0..5 {
                        d = (d << 1) | bit(1);
                    }
                    let dbase = [
                        1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129, 193, 257, 385, 513, 769, 1025, 1537,
                        2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577,
                    ];
                    let dextra = [
                        0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13,
                        13,
                    ];
                    let dist = (dbase[d as usize] + bit(dextra[d as usize])) as usize;
                    for _ in 0..len {
                        out.push(out[out.len() - dist]);
                    }
                }
            }
            if last == 1 {
                break;
            }
        }
        out
    }

    #[test]
    fn zlib_stream_inflates_to_its_input_with_its_adler32() {
        let mut data = vec![7u8; 1000];
        data.extend((0..3000).map(|i| (i * 7 % 251) as u8));
        data.extend(std::iter::repeat_n([1u8, 2, 3], 400).flatten());
        let z = zlib(&data, 301);
        assert_eq!(inflate(&z), data);
        let (mut s1, mut s2) = (1u32, 0u32);
        for &b in &data {
            s1 = (s1 + b as u32) % 65521;
            s2 = (s2 + s1) % 65521;
        }
        assert_eq!(&z[z.len() - 4..], &((s2 << 16) | s1).to_be_bytes());
        assert!(z.len() < data.len(), "flat runs compress");
    }

    #[test]
    fn crc32_matches_the_png_check_value() {
        // The standard check value of CRC-32 (ISO 3309, as PNG uses it) for "123456789".
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
    }

    #[test]
    fn png_has_its_signature_chunks_and_pixels() {
        let mut c = Canvas::new(40, 20);
        c.fill(&[(0.0, 0.0), (20.0, 0.0), (20.0, 20.0), (0.0, 20.0)], [0.0, 0.0, 0.0]);
        let png = c.png();
        assert_eq!(&png[..8], &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
        assert_eq!(&png[12..16], b"IHDR");
        assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 40);
        assert_eq!(u32::from_be_bytes(png[20..24].try_into().unwrap()), 20);
        let idat_len = u32::from_be_bytes(png[33..37].try_into().unwrap()) as usize;
        assert_eq!(&png[37..41], b"IDAT");
        let raw = inflate(&png[41..41 + idat_len]);
        assert_eq!(raw.len(), 20 * (1 + 3 * 40));
        // Row 5: filter byte, 20 black pixels, 20 white ones.
        let row = &raw[5 * 121..6 * 121];
        assert!(row[0] == 0 && row[1..61].iter().all(|&v| v == 0) && row[61..].iter().all(|&v| v == 255));
        assert!(png.ends_with(&[0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xae, 0x42, 0x60, 0x82]));
    }

    #[test]
    fn antialiased_segment_covers_its_width() {
        // A horizontal line 2 px wide along y = 10: rows 9 and 10 fully covered, row 12 untouched.
        let mut c = Canvas::new(30, 20);
        c.segment((5.0, 10.0), (25.0, 10.0), 2.0, [0.0, 0.0, 0.0]);
        let px = |x: usize, y: usize| c.rgb[3 * (y * 30 + x)];
        assert!(px(15, 9) < 1.0 && px(15, 10) < 1.0, "{} {}", px(15, 9), px(15, 10));
        assert_eq!(px(15, 12), 255.0);
        assert_eq!(px(2, 10), 255.0);
    }

    #[test]
    fn every_glyph_parses_and_stays_in_its_cell() {
        for c in (' '..='~').chain(['ü', '±', '²']) {
            for line in polylines(c) {
                assert!(line.iter().all(|&(x, y)| (0.0..=4.0).contains(&x) && (0.0..=8.0).contains(&y)), "{c}");
            }
        }
    }
}
