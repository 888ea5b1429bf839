//! The live view against a stand-in for tev: a TCP server on the loopback interface that
//! decodes every packet as tev's `IpcPacket::IStream` does (written here from tev's `Ipc.h`,
//! not from caustic's encoder), rejects any it could not read, and rebuilds the images from
//! the tiles, so that a test can check an image arrived whole.

use caustic::film::Image;
use caustic::io::tev::{LiveView, TevClient};
use std::collections::HashMap;
use std::io::Read;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::thread::JoinHandle;

/// A packet as tev reads it.
#[derive(Debug, Clone, PartialEq)]
enum Received {
    Create {
        name: String,
        grab_focus: bool,
        width: i32,
        height: i32,
        channels: Vec<String>,
    },
    Update {
        name: String,
        channels: Vec<String>,
        rect: (i32, i32, i32, i32),
        /// Per channel, the rectangle's values, row-major.
        data: Vec<Vec<f32>>,
    },
    Close {
        name: String,
    },
}

/// Reads the fields of one packet, failing on a read past its end, as tev's `IStream` does.
struct Fields<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Fields<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at + n;
        if end > self.bytes.len() {
            return Err(format!("read of {n} bytes at {} past the packet", self.at));
        }
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("bool byte {b}")),
        }
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn i64(&mut self) -> Result<i64, String> {
        Ok(i64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    fn f32_at(&self, index: usize) -> Result<f32, String> {
        let at = self.at + 4 * index;
        let b = self
            .bytes
            .get(at..at + 4)
            .ok_or_else(|| format!("pixel value {index} past the packet"))?;
        Ok(f32::from_le_bytes(b.try_into().unwrap()))
    }
    fn string(&mut self) -> Result<String, String> {
        let rest = &self.bytes[self.at..];
        let nul = rest
            .iter()
            .position(|&b| b == 0)
            .ok_or("string without its NUL")?;
        let s = String::from_utf8(rest[..nul].to_vec()).map_err(|e| e.to_string())?;
        self.at += nul + 1;
        Ok(s)
    }
}

/// Decodes one whole packet (length prefix included).
fn decode(packet: &[u8]) -> Result<Received, String> {
    let mut f = Fields {
        bytes: packet,
        at: 0,
    };
    let length = f.i32()? as usize;
    if length != packet.len() {
        return Err(format!("length {length} for a packet of {}", packet.len()));
    }
    let received = match f.u8()? {
        4 => {
            let grab_focus = f.bool()?;
            let name = f.string()?;
            let (width, height) = (f.i32()?, f.i32()?);
            let n = f.i32()?;
            let channels = (0..n).map(|_| f.string()).collect::<Result<_, _>>()?;
            Received::Create {
                name,
                grab_focus,
                width,
                height,
                channels,
            }
        }
        6 => {
            let _grab_focus = f.bool()?;
            let name = f.string()?;
            let n = f.i32()?;
            if n <= 0 {
                return Err(format!("{n} channels"));
            }
            let channels: Vec<String> = (0..n).map(|_| f.string()).collect::<Result<_, _>>()?;
            let rect = (f.i32()?, f.i32()?, f.i32()?, f.i32()?);
            let offsets: Vec<i64> = (0..n).map(|_| f.i64()).collect::<Result<_, _>>()?;
            let strides: Vec<i64> = (0..n).map(|_| f.i64()).collect::<Result<_, _>>()?;
            let pixels = (rect.2 * rect.3) as usize;
            // tev's check: the data holds the largest `offset + (pixels − 1) · stride`.
            let needed = (0..n as usize)
                .map(|c| offsets[c] as usize + (pixels - 1) * strides[c] as usize + 1)
                .max()
                .unwrap();
            if packet.len() - f.at != 4 * needed {
                return Err(format!(
                    "{} data bytes for {needed} values",
                    packet.len() - f.at
                ));
            }
            let data = (0..n as usize)
                .map(|c| {
                    (0..pixels)
                        .map(|i| f.f32_at(offsets[c] as usize + i * strides[c] as usize))
                        .collect::<Result<Vec<f32>, _>>()
                })
                .collect::<Result<_, _>>()?;
            f.at = packet.len();
            Received::Update {
                name,
                channels,
                rect,
                data,
            }
        }
        2 => Received::Close { name: f.string()? },
        t => return Err(format!("packet type {t} is not one caustic sends")),
    };
    if f.at != packet.len() {
        return Err(format!("{} bytes left over", packet.len() - f.at));
    }
    Ok(received)
}

/// An image as the stand-in holds it: channel planes, and how often each pixel was written.
#[derive(Debug)]
struct Shown {
    width: usize,
    height: usize,
    channels: Vec<String>,
    planes: Vec<Vec<f32>>,
    writes: Vec<u32>,
}

/// What the stand-in saw on one connection.
#[derive(Debug, Default)]
struct Session {
    packets: Vec<Received>,
    images: HashMap<String, Shown>,
}

impl Session {
    fn apply(&mut self, packet: Received) -> Result<(), String> {
        match &packet {
            Received::Create {
                name,
                width,
                height,
                channels,
                ..
            } => {
                let pixels = (*width * *height) as usize;
                self.images.insert(
                    name.clone(),
                    Shown {
                        width: *width as usize,
                        height: *height as usize,
                        channels: channels.clone(),
                        planes: vec![vec![f32::NAN; pixels]; channels.len()],
                        writes: vec![0; pixels],
                    },
                );
            }
            Received::Update {
                name,
                channels,
                rect: (x, y, w, h),
                data,
            } => {
                let image = self
                    .images
                    .get_mut(name)
                    .ok_or(format!("update of {name}, never created"))?;
                let (x, y, w, h) = (*x as usize, *y as usize, *w as usize, *h as usize);
                if x + w > image.width || y + h > image.height {
                    return Err(format!("tile {x},{y} {w}x{h} outside the image"));
                }
                for (c, values) in channels.iter().zip(data) {
                    let plane = image
                        .channels
                        .iter()
                        .position(|n| n == c)
                        .ok_or(format!("channel {c} not created"))?;
                    for (i, v) in values.iter().enumerate() {
                        let pixel = (y + i / w) * image.width + x + i % w;
                        image.planes[plane][pixel] = *v;
                        if plane == 0 {
                            image.writes[pixel] += 1;
                        }
                    }
                }
            }
            Received::Close { name } => {
                self.images.remove(name);
            }
        }
        self.packets.push(packet);
        Ok(())
    }
}

/// Starts the stand-in on a free loopback port; the handle yields what it saw on the first
/// connection once the client hangs up.
fn serve() -> (String, JoinHandle<Result<Session, String>>) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap().to_string();
    let handle = std::thread::spawn(move || {
        let (mut stream, _) = listener.accept().map_err(|e| e.to_string())?;
        stream
            .set_read_timeout(Some(std::time::Duration::from_secs(60)))
            .unwrap();
        read_session(&mut stream)
    });
    (address, handle)
}

fn read_session(stream: &mut TcpStream) -> Result<Session, String> {
    let mut bytes = Vec::new();
    stream.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    let mut session = Session::default();
    let mut at = 0;
    while at < bytes.len() {
        let head = bytes.get(at..at + 4).ok_or("a truncated length")?;
        let length = u32::from_le_bytes(head.try_into().unwrap()) as usize;
        let packet = bytes
            .get(at..at + length)
            .ok_or(format!("a packet of {length} bytes cut short"))?;
        session.apply(decode(packet)?)?;
        at += length;
    }
    Ok(session)
}

/// An image whose every pixel and channel differs, so a misplaced tile shows.
fn gradient(width: u32, height: u32) -> Image {
    let mut image = Image::new(width, height);
    for (i, p) in image.pixels.iter_mut().enumerate() {
        let i = i as f32;
        *p = caustic::color::Rgb::new(i, -i - 0.5, i * 1e-3 + 0.25);
    }
    image
}

/// Checks that the stand-in holds `image` under `name`, every pixel written once per show.
#[track_caller]
fn assert_arrived(session: &Session, name: &str, image: &Image, shows: u32) {
    let shown = &session.images[name];
    assert_eq!(shown.channels, ["R", "G", "B"]);
    assert_eq!(
        (shown.width, shown.height),
        (image.width as usize, image.height as usize)
    );
    assert!(shown.writes.iter().all(|&w| w == shows), "pixels missed");
    for (i, p) in image.pixels.iter().enumerate() {
        let got = [shown.planes[0][i], shown.planes[1][i], shown.planes[2][i]];
        assert_eq!(
            got.map(f32::to_bits),
            p.to_array().map(f32::to_bits),
            "pixel {i}"
        );
    }
}

#[test]
fn a_shown_image_arrives_whole_tile_by_tile() {
    let (address, server) = serve();
    // 300 x 130 is three by two tiles of 128, the last ones partial.
    let image = gradient(300, 130);
    let mut view = LiveView::connect(&address, "gradient");
    assert!(view.is_connected());
    view.show(&image);
    view.show(&image);
    drop(view);
    let session = server.join().unwrap().unwrap();
    assert!(matches!(
        &session.packets[0],
        Received::Create { name, grab_focus: true, width: 300, height: 130, .. } if name == "gradient"
    ));
    // Two shows of six tiles each.
    assert_eq!(session.packets.len(), 1 + 2 * 6);
    assert_arrived(&session, "gradient", &image, 2);
}

#[test]
fn close_image_reaches_the_viewer() {
    let (address, server) = serve();
    let mut client = TevClient::connect(&address).unwrap();
    client.create_image("a", 2, 1, &["Y"]).unwrap();
    client
        .send(&caustic::io::tev::Packet::CloseImage { name: "a".into() })
        .unwrap();
    drop(client);
    let session = server.join().unwrap().unwrap();
    assert_eq!(
        session.packets.last(),
        Some(&Received::Close { name: "a".into() })
    );
    assert!(session.images.is_empty());
}

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    crate::support::fresh_dir(&format!("tev-{name}"))
}

fn caustic(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// `caustic render seed-spheres` at `width × height` with `photons` caustic photons to `out`,
/// sending the image to tev at `address`.
fn render_seed_spheres(
    out: &Path,
    (width, height): (u32, u32),
    photons: u32,
    address: &str,
) -> std::process::Output {
    let (width, height, photons) = (width.to_string(), height.to_string(), photons.to_string());
    caustic(&[
        "render",
        "seed-spheres",
        "--width",
        &width,
        "--height",
        &height,
        "--photons",
        &photons,
        "-o",
        out.to_str().unwrap(),
        "--tev",
        address,
    ])
}

#[test]
fn render_with_tev_sends_the_image_it_writes() {
    let (address, server) = serve();
    let dir = scratch("render");
    let out = dir.join("seed.exr");
    let run = render_seed_spheres(&out, (160, 120), 20000, &address);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let session = server.join().unwrap().unwrap();
    let written = caustic::io::image::read_exr(&out).unwrap();
    assert_arrived(&session, "seed.exr", &written, 1);
}

#[test]
fn a_refused_connection_is_one_warning_and_the_render_goes_on() {
    // A port nobody listens on: bound, then let go.
    let address = {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        listener.local_addr().unwrap().to_string()
    };
    let dir = scratch("refused");
    let out = dir.join("seed.png");
    let run = render_seed_spheres(&out, (40, 30), 2000, &address);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(out.exists());
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("tev")).collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(
        warnings[0].starts_with("warning: tev at 127.0.0.1:"),
        "{stderr}"
    );
}

#[test]
fn a_tev_value_that_is_no_address_is_bad_input() {
    let dir = scratch("bad-address");
    let out = dir.join("x.png");
    // `--tev` swallowing the scene name is caught, not taken for a host.
    let run = caustic(&[
        "render",
        "-o",
        out.to_str().unwrap(),
        "--tev",
        "seed-spheres",
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("HOST:PORT"), "{stderr}");
    assert!(!out.exists());
}
