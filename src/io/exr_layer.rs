//! How caustic reads the pixels of an OpenEXR file, rendered image or texture alike: the first
//! valid layer at its largest resolution level, every channel as flat samples, and every
//! attribute (the readers pick what they know from them).

use exr::prelude::*;

/// An OpenEXR file's first valid layer, every channel, with its attributes.
pub type FirstLayer = Image<Layer<AnyChannels<FlatSamples>>>;

/// The first valid layer of the OpenEXR file `source` holds.
pub fn read_first_layer(
    source: impl std::io::Read + std::io::Seek,
) -> exr::error::Result<FirstLayer> {
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(source)
}
