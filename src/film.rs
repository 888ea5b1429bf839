//! The image being rendered: linear RGB pixels, and their conversion for display.

use crate::color::{Rgb, linear_to_srgb};

/// A linear RGB image, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels.
    pub pixels: Vec<Rgb>,
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![Rgb::ZERO; width as usize * height as usize],
        }
    }

    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// 8-bit sRGB bytes (RGB, row-major), after multiplying by `2^exposure` and clamping.
    pub fn to_srgb8(&self, exposure: f32) -> Vec<u8> {
        let scale = exposure.exp2();
        self.pixels
            .iter()
            .flat_map(|p| p.to_array())
            .map(|v| (linear_to_srgb(v * scale) * 255.0 + 0.5) as u8)
            .collect()
    }
}

/// The pixels of a render layer (an AOV): three channels or one.
#[derive(Clone, Debug, PartialEq)]
pub enum LayerPixels {
    /// Written as `NAME.R`, `NAME.G`, `NAME.B`.
    Rgb(Vec<Rgb>),
    /// Written as `NAME.Y` (depth, for example).
    Y(Vec<f32>),
}

impl LayerPixels {
    /// How many pixels the layer holds.
    pub fn len(&self) -> usize {
        match self {
            Self::Rgb(p) => p.len(),
            Self::Y(p) => p.len(),
        }
    }

    /// Whether the layer holds no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Channels per pixel: 3 or 1.
    pub fn channels(&self) -> usize {
        match self {
            Self::Rgb(_) => 3,
            Self::Y(_) => 1,
        }
    }

    /// The suffixes of the layer's channel names, in the order [`Self::channels`] counts them.
    pub fn channel_suffixes(&self) -> &'static [&'static str] {
        match self {
            Self::Rgb(_) => &["R", "G", "B"],
            Self::Y(_) => &["Y"],
        }
    }
}

/// The render layers caustic writes beside the beauty image (`--layers`), by their names in
/// the file. The light layers (direct, caustic, indirect, specular, emission) add up to the
/// beauty image; see docs/layers.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LayerKind {
    /// Light from the lights at the first diffuse or glossy surface the camera sees directly.
    Direct,
    /// Everything the caustic photon map contributes.
    Caustic,
    /// Light that arrived after the first diffuse or glossy surface.
    Indirect,
    /// Light at the first diffuse or glossy surface when the camera sees it in a mirror or
    /// through glass (caustic map aside).
    Specular,
    /// Emitters and the background seen directly or through mirrors and glass.
    Emission,
    /// Light scattered towards the camera by a participating medium at the first non-delta
    /// scattering it sees (fog, smoke, murky water; the volumetric caustic is `caustic`'s).
    Volume,
    /// The diffuse albedo of the first diffuse or glossy surface seen.
    Albedo,
    /// The shading normal at the first hit, world space.
    Normal,
    /// The distance to the first hit (one channel, `depth.Y`).
    Depth,
    /// The first hit point, world space.
    Position,
    /// The variance of each pixel's mean over the passes (from their spread).
    Variance,
}

impl LayerKind {
    /// Every layer, in the order they are written.
    pub const ALL: [LayerKind; 11] = [
        LayerKind::Direct,
        LayerKind::Caustic,
        LayerKind::Indirect,
        LayerKind::Specular,
        LayerKind::Emission,
        LayerKind::Volume,
        LayerKind::Albedo,
        LayerKind::Normal,
        LayerKind::Depth,
        LayerKind::Position,
        LayerKind::Variance,
    ];

    /// The name in the file (channels `NAME.R`, `.G`, `.B`, or `NAME.Y`).
    pub fn name(self) -> &'static str {
        match self {
            LayerKind::Direct => "direct",
            LayerKind::Caustic => "caustic",
            LayerKind::Indirect => "indirect",
            LayerKind::Specular => "specular",
            LayerKind::Emission => "emission",
            LayerKind::Volume => "volume",
            LayerKind::Albedo => "albedo",
            LayerKind::Normal => "normal",
            LayerKind::Depth => "depth",
            LayerKind::Position => "position",
            LayerKind::Variance => "variance",
        }
    }

    /// The layer of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The layers a list of names asks for (`--layers`, `[render] layers`, Python's
    /// `layers=`): each a layer's name or `all` for every layer; sorted into the order of
    /// [`Self::ALL`], each once. The one place that reads such lists, so that they mean the
    /// same everywhere.
    pub fn from_names<'a>(
        names: impl IntoIterator<Item = &'a str>,
    ) -> Result<Vec<Self>, UnknownLayer> {
        let mut kinds = Vec::new();
        for name in names {
            if name == "all" {
                kinds.extend(Self::ALL);
            } else {
                kinds.push(Self::from_name(name).ok_or_else(|| UnknownLayer(name.to_string()))?);
            }
        }
        kinds.sort();
        kinds.dedup();
        Ok(kinds)
    }

    /// Whether the layer is a share of the beauty image's light (the six sum to it).
    pub fn is_light(self) -> bool {
        matches!(
            self,
            LayerKind::Direct
                | LayerKind::Caustic
                | LayerKind::Indirect
                | LayerKind::Specular
                | LayerKind::Emission
                | LayerKind::Volume
        )
    }
}

/// A name in a list of layers that is neither a layer's nor `all`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown layer `{0}`; expected `all` or some of {names}", names = layer_names())]
pub struct UnknownLayer(pub String);

/// The layers' names, comma-separated, for messages.
fn layer_names() -> String {
    LayerKind::ALL.map(LayerKind::name).join(", ")
}

/// A named render layer beside the beauty image, the same size as it.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// The name: ASCII letters, digits and `_` (the file's channels are `NAME.R` ...).
    pub name: String,
    /// Row-major pixels, like [`Image::pixels`].
    pub pixels: LayerPixels,
}

impl Layer {
    /// Whether `name` can name a layer: non-empty ASCII letters, digits and `_`, so that
    /// `NAME.R` is unambiguous in a file and in a compositor.
    pub fn valid_name(name: &str) -> bool {
        !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_lists_name_layers_or_all_and_come_out_sorted_once_each() {
        assert_eq!(
            LayerKind::from_names(["depth", "caustic", "depth"]),
            Ok(vec![LayerKind::Caustic, LayerKind::Depth])
        );
        assert_eq!(
            LayerKind::from_names(["albedo", "all"]),
            Ok(LayerKind::ALL.to_vec())
        );
        assert_eq!(LayerKind::from_names([]), Ok(vec![]));
        let e = LayerKind::from_names(["caustic", "caustics"]).unwrap_err();
        assert_eq!(e, UnknownLayer("caustics".into()));
        assert!(
            e.to_string().starts_with(
                "unknown layer `caustics`; expected `all` or some of direct, caustic,"
            )
        );
    }
}
