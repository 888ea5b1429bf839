//! A live view in the [tev](https://github.com/Tom94/tev) image viewer, over its TCP protocol.
//!
//! tev listens on `127.0.0.1:14158` by default; a renderer connects, creates an image with its
//! channels and sends rectangles of pixels as they are ready, and tev shows them at once. This
//! is the protocol pbrt-v4's `--display-server` speaks, so anything that works with one works
//! with the other.
//!
//! # The protocol
//! Every packet is little-endian and framed by its own length:
//!
//! | bytes | what |
//! |---|---|
//! | 4 | `u32` length of the whole packet, these four bytes included |
//! | 1 | the [`PacketType`] |
//! | … | the packet's fields |
//!
//! Fields are `bool` (one byte, 0 or 1), `i32`, `i64`, `f32` (little-endian) and strings (UTF-8
//! bytes then a NUL). The packets caustic sends:
//!
//! - **CreateImage** (4): grab focus, image name, width, height (`i32`), channel count (`i32`),
//!   the channel names. An image of that name already open is replaced.
//! - **UpdateImage** v3 (6): grab focus, image name, channel count, the channel names, the
//!   rectangle `x`, `y`, `width`, `height` (`i32`), then per channel an `i64` offset and an
//!   `i64` stride into the `f32` data that follows (channel `c` of the rectangle's pixel `i` is
//!   `data[offset[c] + i · stride[c]]`, pixels row-major in the rectangle).
//! - **CloseImage** (2): image name.
//! - **OpenImage** v2 (7): grab focus, a file path, a channel selector: tev loads the file.
//! - **ReloadImage** (1): grab focus, image name: tev reads the image's file again.
//!
//! [`Packet::encode`] writes them; [`TevClient`] sends them; [`LiveView`] is what a render uses
//! (it warns once and steps aside when tev is not there, so a render never fails for it).

use crate::film::Image;
use std::fmt;
use std::io::{self, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::time::Duration;

/// Where tev listens unless told otherwise.
pub const DEFAULT_ADDRESS: &str = "127.0.0.1:14158";

/// Side of the square tiles an image is sent in: 128² pixels of three channels is a 196 KiB
/// packet, small enough for tev's 1 MiB receive buffer and for the viewer to show progress.
pub const TILE: u32 = 128;

/// How long to wait for tev to accept a connection before rendering without it.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// How long a send may block before the viewer is taken to be gone: a stalled viewer must not
/// stall the render.
const WRITE_TIMEOUT: Duration = Duration::from_secs(10);

/// The packet types of tev's protocol (`IpcPacket::EType` in tev's `Ipc.h`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum PacketType {
    /// Open an image file, the channel selector after a colon in the path (older form).
    OpenImage = 0,
    /// Read an open image's file again.
    ReloadImage = 1,
    /// Close an image.
    CloseImage = 2,
    /// Pixels of one channel (oldest form).
    UpdateImage = 3,
    /// A new image of given size and channels.
    CreateImage = 4,
    /// Pixels of several channels, one plane after another.
    UpdateImageV2 = 5,
    /// Pixels of several channels at any offset and stride.
    UpdateImageV3 = 6,
    /// Open an image file, path and channel selector apart.
    OpenImageV2 = 7,
    /// Vector graphics drawn over an image.
    VectorGraphics = 8,
}

/// A packet caustic sends to tev.
#[derive(Clone, Debug, PartialEq)]
pub enum Packet {
    /// A new image of `width × height` pixels with these channels (e.g. `R`, `G`, `B`).
    CreateImage {
        /// The image's name in tev.
        name: String,
        /// Whether tev should switch to the image.
        grab_focus: bool,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// Channel names, in order.
        channels: Vec<String>,
    },
    /// The pixels of the rectangle at `(x, y)` of size `width × height`, for some channels.
    UpdateImage {
        /// The image's name in tev.
        name: String,
        /// Whether tev should switch to the image.
        grab_focus: bool,
        /// The channels sent, each with its plane of `width · height` values, row-major.
        channels: Vec<(String, Vec<f32>)>,
        /// Left column of the rectangle.
        x: u32,
        /// Top row of the rectangle.
        y: u32,
        /// Width of the rectangle.
        width: u32,
        /// Height of the rectangle.
        height: u32,
    },
    /// Close the image of this name.
    CloseImage {
        /// The image's name in tev.
        name: String,
    },
    /// Load an image file into tev.
    OpenImage {
        /// The file, as tev (on the same machine) should find it.
        path: String,
        /// Which channels to show (empty: all).
        channel_selector: String,
        /// Whether tev should switch to the image.
        grab_focus: bool,
    },
    /// Read the file of an open image again.
    ReloadImage {
        /// The image's name in tev.
        name: String,
        /// Whether tev should switch to the image.
        grab_focus: bool,
    },
}

/// Why a packet cannot be sent: tev's frame length is a `u32`, and sizes are `i32`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodeError {
    /// A size or coordinate does not fit tev's `i32`.
    #[error("{0} does not fit in the protocol's 32-bit integer")]
    TooLarge(&'static str),
    /// The packet would be longer than the 4 GiB a frame can say.
    #[error("packet of {0} bytes is longer than a tev frame can be")]
    FrameTooLong(usize),
    /// A channel's plane does not have one value per pixel of the rectangle.
    #[error("channel {name} has {found} values for a rectangle of {expected} pixels")]
    PlaneSize {
        /// The channel.
        name: String,
        /// Values given.
        found: usize,
        /// Pixels in the rectangle.
        expected: usize,
    },
    /// A name holds a NUL byte, which ends strings on the wire.
    #[error("name {0:?} holds a NUL byte")]
    NulInName(String),
}

/// Builds one packet: reserves the length, writes fields, fills the length in at the end.
struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    fn new(kind: PacketType) -> Self {
        let mut bytes = Vec::with_capacity(64);
        bytes.extend_from_slice(&[0; 4]);
        bytes.push(kind as u8);
        Self { bytes }
    }

    fn bool(&mut self, v: bool) {
        self.bytes.push(u8::from(v));
    }

    fn i32(&mut self, what: &'static str, v: u32) -> Result<(), EncodeError> {
        let v = i32::try_from(v).map_err(|_| EncodeError::TooLarge(what))?;
        self.bytes.extend_from_slice(&v.to_le_bytes());
        Ok(())
    }

    fn i64(&mut self, v: i64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// What every packet but `CloseImage` begins with: whether tev is to focus the image, and
    /// the image's name (or path).
    fn focus_and_name(&mut self, grab_focus: bool, name: &str) -> Result<(), EncodeError> {
        self.bool(grab_focus);
        self.str(name)
    }

    fn str(&mut self, s: &str) -> Result<(), EncodeError> {
        if s.as_bytes().contains(&0) {
            return Err(EncodeError::NulInName(s.to_string()));
        }
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
        Ok(())
    }

    fn finish(mut self) -> Result<Vec<u8>, EncodeError> {
        let len = u32::try_from(self.bytes.len())
            .map_err(|_| EncodeError::FrameTooLong(self.bytes.len()))?;
        self.bytes[..4].copy_from_slice(&len.to_le_bytes());
        Ok(self.bytes)
    }
}

impl Packet {
    /// The packet's type on the wire.
    pub fn kind(&self) -> PacketType {
        match self {
            Packet::CreateImage { .. } => PacketType::CreateImage,
            Packet::UpdateImage { .. } => PacketType::UpdateImageV3,
            Packet::CloseImage { .. } => PacketType::CloseImage,
            Packet::OpenImage { .. } => PacketType::OpenImageV2,
            Packet::ReloadImage { .. } => PacketType::ReloadImage,
        }
    }

    /// The packet as tev reads it, length prefix included.
    pub fn encode(&self) -> Result<Vec<u8>, EncodeError> {
        let mut w = Writer::new(self.kind());
        match self {
            Packet::CreateImage {
                name,
                grab_focus,
                width,
                height,
                channels,
            } => {
                w.focus_and_name(*grab_focus, name)?;
                w.i32("image width", *width)?;
                w.i32("image height", *height)?;
                w.i32("channel count", channels.len() as u32)?;
                for c in channels {
                    w.str(c)?;
                }
            }
            Packet::UpdateImage {
                name,
                grab_focus,
                channels,
                x,
                y,
                width,
                height,
            } => {
                let pixels = *width as usize * *height as usize;
                w.focus_and_name(*grab_focus, name)?;
                w.i32("channel count", channels.len() as u32)?;
                for (c, plane) in channels {
                    if plane.len() != pixels {
                        return Err(EncodeError::PlaneSize {
                            name: c.clone(),
                            found: plane.len(),
                            expected: pixels,
                        });
                    }
                    w.str(c)?;
                }
                w.i32("x", *x)?;
                w.i32("y", *y)?;
                w.i32("tile width", *width)?;
                w.i32("tile height", *height)?;
                // Planes one after another: channel c starts at c · pixels, stride 1.
                for c in 0..channels.len() {
                    w.i64((c * pixels) as i64);
                }
                for _ in channels {
                    w.i64(1);
                }
                w.bytes.reserve(4 * pixels * channels.len());
                for (_, plane) in channels {
                    for v in plane {
                        w.bytes.extend_from_slice(&v.to_le_bytes());
                    }
                }
            }
            Packet::CloseImage { name } => w.str(name)?,
            Packet::OpenImage {
                path,
                channel_selector,
                grab_focus,
            } => {
                w.focus_and_name(*grab_focus, path)?;
                w.str(channel_selector)?;
            }
            Packet::ReloadImage { name, grab_focus } => {
                w.focus_and_name(*grab_focus, name)?;
            }
        }
        w.finish()
    }
}

/// The tiles `(x, y, width, height)` that cover a `width × height` image, row by row.
pub fn tiles(width: u32, height: u32) -> impl Iterator<Item = (u32, u32, u32, u32)> {
    (0..height.div_ceil(TILE)).flat_map(move |ty| {
        (0..width.div_ceil(TILE)).map(move |tx| {
            let (x, y) = (tx * TILE, ty * TILE);
            (x, y, TILE.min(width - x), TILE.min(height - y))
        })
    })
}

/// A connection to a running tev.
pub struct TevClient {
    stream: TcpStream,
}

/// Why talking to tev failed.
#[derive(Debug, thiserror::Error)]
pub enum TevError {
    /// The address is not `HOST:PORT`, or names no host.
    #[error("{address}: {message}")]
    Address {
        /// The address as given.
        address: String,
        /// What is wrong with it.
        message: String,
    },
    /// Connecting or sending failed.
    #[error("{0}")]
    Io(#[from] io::Error),
    /// A packet cannot be encoded.
    #[error(transparent)]
    Encode(#[from] EncodeError),
}

/// Checks that `address` is `HOST:PORT` with a port number, as `--tev` takes it.
pub fn parse_address(address: &str) -> Result<String, String> {
    let Some((host, port)) = address.rsplit_once(':') else {
        return Err(format!(
            "expected HOST:PORT (tev listens on {DEFAULT_ADDRESS} by default), found `{address}`"
        ));
    };
    if host.is_empty() {
        return Err(format!("no host before the port in `{address}`"));
    }
    match port.parse::<u16>() {
        Ok(p) if p > 0 => Ok(address.to_string()),
        _ => Err(format!(
            "the port of `{address}` must be a number from 1 to 65535, found `{port}`"
        )),
    }
}

impl TevClient {
    /// Connects to tev at `address` (`HOST:PORT`), trying each address the host resolves to,
    /// each for at most two seconds.
    pub fn connect(address: &str) -> Result<Self, TevError> {
        parse_address(address).map_err(|message| TevError::Address {
            address: address.to_string(),
            message,
        })?;
        let addrs: Vec<_> = address
            .to_socket_addrs()
            .map_err(|e| TevError::Address {
                address: address.to_string(),
                message: e.to_string(),
            })?
            .collect();
        let mut last = io::Error::new(io::ErrorKind::NotFound, "the host has no address");
        for addr in addrs {
            match TcpStream::connect_timeout(&addr, CONNECT_TIMEOUT) {
                Ok(stream) => {
                    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
                    // Tiles are whole packets: send each as soon as it is written.
                    stream.set_nodelay(true)?;
                    return Ok(Self { stream });
                }
                Err(e) => last = e,
            }
        }
        Err(TevError::Io(last))
    }

    /// Sends one packet.
    pub fn send(&mut self, packet: &Packet) -> Result<(), TevError> {
        self.stream.write_all(&packet.encode()?)?;
        Ok(())
    }

    /// Creates (or replaces) image `name` in tev with these channels.
    pub fn create_image(
        &mut self,
        name: &str,
        width: u32,
        height: u32,
        channels: &[&str],
    ) -> Result<(), TevError> {
        self.send(&Packet::CreateImage {
            name: name.to_string(),
            grab_focus: true,
            width,
            height,
            channels: channels.iter().map(|c| c.to_string()).collect(),
        })
    }

    /// Sends every pixel of `channels` (name and a row-major plane of `width · height`
    /// values each) to image `name`, tile by tile.
    pub fn update_image(
        &mut self,
        name: &str,
        width: u32,
        height: u32,
        channels: &[(&str, &[f32])],
    ) -> Result<(), TevError> {
        for (channel, plane) in channels {
            if plane.len() != width as usize * height as usize {
                return Err(EncodeError::PlaneSize {
                    name: channel.to_string(),
                    found: plane.len(),
                    expected: width as usize * height as usize,
                }
                .into());
            }
        }
        for (x, y, w, h) in tiles(width, height) {
            let channels = channels
                .iter()
                .map(|(c, plane)| {
                    let tile = (y..y + h)
                        .flat_map(|row| {
                            let start = (row * width + x) as usize;
                            plane[start..start + w as usize].iter().copied()
                        })
                        .collect();
                    (c.to_string(), tile)
                })
                .collect();
            self.send(&Packet::UpdateImage {
                name: name.to_string(),
                grab_focus: false,
                channels,
                x,
                y,
                width: w,
                height: h,
            })?;
        }
        Ok(())
    }
}

/// The RGB planes of `image`, as the live view sends them.
pub fn rgb_planes(image: &Image) -> [Vec<f32>; 3] {
    let mut planes = [const { Vec::new() }; 3];
    for (c, plane) in planes.iter_mut().enumerate() {
        *plane = image.pixels.iter().map(|p| p[c]).collect();
    }
    planes
}

/// A render's view in tev: connected when the render starts, the image created (or replaced)
/// with the [`CHANNELS`] at the first [`LiveView::show`] and sent again at each, tile by tile.
/// If tev cannot be reached, or goes away, it warns once on standard error and does nothing
/// more: a live view never stops a render.
pub struct LiveView {
    client: Option<TevClient>,
    name: String,
    address: String,
    /// The size the image was created with in tev, once it has been.
    created: Option<(u32, u32)>,
}

impl fmt::Debug for LiveView {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LiveView")
            .field("name", &self.name)
            .field("address", &self.address)
            .field("connected", &self.is_connected())
            .finish()
    }
}

/// The channels the live view shows: the beauty image.
pub const CHANNELS: [&str; 3] = ["R", "G", "B"];

impl LiveView {
    /// Connects to tev at `address` for an image called `name`. On failure the view is
    /// disconnected and one warning has been printed.
    pub fn connect(address: &str, name: &str) -> Self {
        let mut view = Self {
            client: None,
            name: name.to_string(),
            address: address.to_string(),
            created: None,
        };
        match TevClient::connect(address) {
            Ok(client) => view.client = Some(client),
            Err(e) => view.warn(&e),
        }
        view
    }

    /// Whether the view still talks to tev.
    pub fn is_connected(&self) -> bool {
        self.client.is_some()
    }

    /// Sends the whole of `image`, creating the image in tev first if it is not there in this
    /// size yet.
    pub fn show(&mut self, image: &Image) {
        let size = (image.width, image.height);
        if self.created != Some(size) {
            self.try_send(|c, name| c.create_image(name, size.0, size.1, &CHANNELS));
            self.created = Some(size);
        }
        let [r, g, b] = rgb_planes(image);
        self.try_send(|c, name| {
            c.update_image(name, size.0, size.1, &[("R", &r), ("G", &g), ("B", &b)])
        });
    }

    fn try_send(&mut self, f: impl FnOnce(&mut TevClient, &str) -> Result<(), TevError>) {
        let Some(client) = self.client.as_mut() else {
            return;
        };
        if let Err(e) = f(client, &self.name) {
            self.client = None;
            self.warn(&e);
        }
    }

    fn warn(&self, e: &dyn fmt::Display) {
        eprintln!(
            "warning: tev at {}: {e}; rendering without the live view",
            self.address
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_image_is_framed_by_its_length() {
        let bytes = Packet::CloseImage { name: "ab".into() }.encode().unwrap();
        assert_eq!(bytes, [8, 0, 0, 0, 2, b'a', b'b', 0]);
    }

    #[test]
    fn create_image_lays_out_fields_in_tev_order() {
        let bytes = Packet::CreateImage {
            name: "x".into(),
            grab_focus: true,
            width: 3,
            height: 2,
            channels: vec!["R".into(), "G".into()],
        }
        .encode()
        .unwrap();
        let expected: Vec<u8> = [
            &24u32.to_le_bytes()[..],
            &[4, 1, b'x', 0],
            &3i32.to_le_bytes(),
            &2i32.to_le_bytes(),
            &2i32.to_le_bytes(),
            b"R\0G\0",
        ]
        .concat();
        assert_eq!(bytes, expected);
    }

    #[test]
    fn update_image_checks_plane_sizes() {
        let packet = Packet::UpdateImage {
            name: "x".into(),
            grab_focus: false,
            channels: vec![("R".into(), vec![0.0; 5])],
            x: 0,
            y: 0,
            width: 2,
            height: 2,
        };
        assert!(matches!(
            packet.encode(),
            Err(EncodeError::PlaneSize {
                found: 5,
                expected: 4,
                ..
            })
        ));
    }

    #[test]
    fn names_with_nul_are_refused() {
        let packet = Packet::CloseImage {
            name: "a\0b".into(),
        };
        assert!(matches!(packet.encode(), Err(EncodeError::NulInName(_))));
    }

    #[test]
    fn tiles_cover_the_image_once() {
        let (w, h) = (300, 130);
        let mut covered = vec![0u8; (w * h) as usize];
        for (x, y, tw, th) in tiles(w, h) {
            assert!(tw <= TILE && th <= TILE && tw > 0 && th > 0);
            for row in y..y + th {
                for col in x..x + tw {
                    covered[(row * w + col) as usize] += 1;
                }
            }
        }
        assert!(covered.iter().all(|&c| c == 1));
    }

    #[test]
    fn addresses_need_a_host_and_a_port() {
        assert!(parse_address("127.0.0.1:14158").is_ok());
        assert!(parse_address("localhost:1").is_ok());
        assert!(parse_address("[::1]:14158").is_ok());
        assert!(parse_address("scene.toml").is_err());
        assert!(parse_address(":14158").is_err());
        assert!(parse_address("host:0").is_err());
        assert!(parse_address("host:port").is_err());
    }
}
