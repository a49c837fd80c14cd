//! Pixel windows of an image: the crop window of a render (pbrt's
//! `--pixelbounds`) and its deterministic split into the tiles of a render
//! farm. Every pixel is a pure function of the scene and its coordinates
//! (see [`crate::render::sampler`]), so a window's pixels are bit for bit
//! those of the whole image.

/// Pixels `x0..x1` × `y0..y1` (half-open) of an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelBounds {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum BoundsError {
    #[error("crop {0}: expected X0 Y0 X1 Y1 with X0 < X1 <= {1} and Y0 < Y1 <= {2}")]
    Crop(PixelBounds, u32, u32),
    #[error("tile {0}/{1}: expected I/N with 0 <= I < N")]
    Index(u32, u32),
    #[error("tile {0}/{1}: the window has only {2} rows, fewer than {1} tiles")]
    TooMany(u32, u32, u32),
}

impl std::fmt::Display for PixelBounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} {} {}", self.x0, self.y0, self.x1, self.y1)
    }
}

impl std::str::FromStr for PixelBounds {
    type Err = String;
    /// `X0 Y0 X1 Y1`, as [`Display`](std::fmt::Display) writes it.
    fn from_str(s: &str) -> Result<Self, String> {
        let v: Vec<u32> = s
            .split_whitespace()
            .map(|t| t.parse::<u32>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("`{s}`: expected four pixel coordinates X0 Y0 X1 Y1"))?;
        match v[..] {
            [x0, y0, x1, y1] if x0 < x1 && y0 < y1 => Ok(Self { x0, y0, x1, y1 }),
            _ => Err(format!(
                "`{s}`: expected four pixel coordinates X0 Y0 X1 Y1 with X0 < X1 and Y0 < Y1"
            )),
        }
    }
}

impl PixelBounds {
    /// The whole `width` × `height` image.
    pub fn full(width: u32, height: u32) -> Self {
        Self {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        }
    }

    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    pub fn area(&self) -> u64 {
        self.width() as u64 * self.height() as u64
    }

    /// Whether `inner` lies inside `self`.
    pub fn contains(&self, inner: &PixelBounds) -> bool {
        inner.x0 >= self.x0 && inner.y0 >= self.y0 && inner.x1 <= self.x1 && inner.y1 <= self.y1
    }

    /// The common pixels, if any.
    pub fn intersection(&self, other: &PixelBounds) -> Option<PixelBounds> {
        let b = PixelBounds {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        };
        (b.x0 < b.x1 && b.y0 < b.y1).then_some(b)
    }

    /// A crop window checked against a `width` × `height` image.
    pub fn crop(self, width: u32, height: u32) -> Result<Self, BoundsError> {
        if self.x0 < self.x1 && self.y0 < self.y1 && self.x1 <= width && self.y1 <= height {
            Ok(self)
        } else {
            Err(BoundsError::Crop(self, width, height))
        }
    }

    /// Tile `i` of `n`: band `i` of `n` bands of whole rows, the first
    /// `rows % n` bands one row taller. Bands keep the tiles of a PNG
    /// contiguous rows and the split a function of (window, i, n) alone.
    pub fn tile(&self, i: u32, n: u32) -> Result<Self, BoundsError> {
        if n == 0 || i >= n {
            return Err(BoundsError::Index(i, n));
        }
        let rows = self.height();
        if rows < n {
            return Err(BoundsError::TooMany(i, n, rows));
        }
        let (base, extra) = (rows / n, rows % n);
        let start = |k: u32| self.y0 + k * base + k.min(extra);
        Ok(Self {
            y0: start(i),
            y1: start(i + 1),
            ..*self
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_the_window_without_overlap() {
        let w = PixelBounds {
            x0: 3,
            y0: 5,
            x1: 50,
            y1: 28,
        };
        for n in 1..=23 {
            let tiles: Vec<_> = (0..n).map(|i| w.tile(i, n).unwrap()).collect();
            assert_eq!(tiles[0].y0, w.y0);
            assert_eq!(tiles[n as usize - 1].y1, w.y1);
            for t in tiles.windows(2) {
                assert_eq!(t[0].y1, t[1].y0);
                assert!(t[0].height() >= t[1].height() && t[0].height() - t[1].height() <= 1);
            }
            assert!(tiles
                .iter()
                .all(|t| t.x0 == w.x0 && t.x1 == w.x1 && t.height() > 0));
        }
        assert!(matches!(w.tile(0, 24), Err(BoundsError::TooMany(..))));
        assert!(matches!(w.tile(4, 4), Err(BoundsError::Index(4, 4))));
        assert!(matches!(w.tile(0, 0), Err(BoundsError::Index(0, 0))));
    }

    #[test]
    fn crop_windows_parse_and_are_checked() {
        let b: PixelBounds = "1 2 30 40".parse().unwrap();
        assert_eq!(b.to_string().parse::<PixelBounds>().unwrap(), b);
        assert!("1 2 30".parse::<PixelBounds>().is_err());
        assert!("5 2 5 40".parse::<PixelBounds>().is_err());
        assert!(b.crop(30, 40).is_ok());
        assert!(b.crop(29, 40).is_err());
        assert_eq!(
            b.intersection(&PixelBounds::full(10, 10)),
            Some(PixelBounds {
                x0: 1,
                y0: 2,
                x1: 10,
                y1: 10
            })
        );
        assert_eq!(b.intersection(&"30 0 31 1".parse().unwrap()), None);
    }
}
