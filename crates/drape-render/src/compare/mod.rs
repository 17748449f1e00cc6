//! Two pictures side by side, each under a label: the with/without comparisons.

mod font;

use crate::scene::Srgb;
use image::{Rgba, RgbaImage};

/// Layout of a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareStyle {
    /// Pixel size of the label font (a 5×7 grid scaled by this). Default 2.
    pub scale: u32,
    /// Gap between the two pictures [pixels]. Default 4.
    pub gap: u32,
    /// Colour of the label band and the gap. Default white.
    pub paper: Srgb,
    /// Colour of the label text. Default near-black.
    pub ink: Srgb,
}

impl Default for CompareStyle {
    fn default() -> Self {
        CompareStyle { scale: 2, gap: 4, paper: [255, 255, 255], ink: [24, 24, 28] }
    }
}

impl CompareStyle {
    /// Height of the label band above the pictures [pixels].
    pub fn band(&self) -> u32 {
        font::line_height(self.scale) + 4 * self.scale
    }

    /// The size of the comparison of two pictures of these sizes.
    pub fn size(&self, left: (u32, u32), right: (u32, u32)) -> (u32, u32) {
        (left.0 + self.gap + right.0, self.band() + left.1.max(right.1))
    }
}

/// `left` and `right` next to each other, each with its label centred above
/// it (a label too wide is cut at the picture's edge).
pub fn side_by_side(left: &RgbaImage, right: &RgbaImage, labels: [&str; 2], style: &CompareStyle) -> RgbaImage {
    let (w, h) = style.size(left.dimensions(), right.dimensions());
    let paper = Rgba([style.paper[0], style.paper[1], style.paper[2], 255]);
    let mut out = RgbaImage::from_pixel(w, h, paper);
    let band = style.band();
    let x_right = left.width() + style.gap;
    image::imageops::replace(&mut out, left, 0, band as i64);
    image::imageops::replace(&mut out, right, x_right as i64, band as i64);
    for (label, x0, width) in [(labels[0], 0, left.width()), (labels[1], x_right, right.width())] {
        draw_label(&mut out, label, x0, width, style);
    }
    out
}

fn draw_label(out: &mut RgbaImage, text: &str, x0: u32, width: u32, style: &CompareStyle) {
    let tw = font::text_width(text, style.scale);
    let left = x0 + width.saturating_sub(tw) / 2;
    let top = 2 * style.scale;
    let ink = Rgba([style.ink[0], style.ink[1], style.ink[2], 255]);
    font::for_each_pixel(text, style.scale, |x, y| {
        let (px, py) = (left + x, top + y);
        if px < x0 + width && px < out.width() && py < out.height() {
            out.put_pixel(px, py, ink);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pictures_are_copied_whole_and_labels_stay_in_the_band() {
        let left = RgbaImage::from_fn(30, 20, |x, y| Rgba([x as u8, y as u8, 1, 255]));
        let right = RgbaImage::from_fn(40, 10, |x, y| Rgba([x as u8, y as u8, 2, 255]));
        let s = CompareStyle::default();
        let out = side_by_side(&left, &right, ["ab", "with-self 2"], &s);
        assert_eq!(out.dimensions(), (30 + 4 + 40, s.band() + 20));
        for (x, y, p) in left.enumerate_pixels() {
            assert_eq!(out.get_pixel(x, y + s.band()), p);
        }
        for (x, y, p) in right.enumerate_pixels() {
            assert_eq!(out.get_pixel(x + 34, y + s.band()), p);
        }
        let ink = Rgba([24, 24, 28, 255]);
        let inked: Vec<(u32, u32)> = out.enumerate_pixels().filter(|(_, _, p)| **p == ink).map(|(x, y, _)| (x, y)).collect();
        assert!(inked.iter().all(|&(_, y)| y < s.band()));
        // Both labels are drawn, each over its own picture.
        assert!(inked.iter().any(|&(x, _)| x < 30) && inked.iter().any(|&(x, _)| x >= 34));
    }

    #[test]
    fn text_width_counts_cells() {
        assert_eq!(font::text_width("", 2), 0);
        assert_eq!(font::text_width("ABC", 2), 3 * 12 - 2);
        let mut n = 0;
        font::for_each_pixel("-", 1, |_, y| {
            assert_eq!(y, 3);
            n += 1;
        });
        assert_eq!(n, 5);
    }
}
