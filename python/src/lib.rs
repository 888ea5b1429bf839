//! `caustic._native`: the Rust half of the `caustic` Python package.
//!
//! A thin layer over the library: scenes are loaded by the same readers as the command line's
//! (`caustic::io`), rendered by `caustic::render::render` with the GIL released, and handed
//! back as raw `float32` bytes that `caustic/__init__.py` views as a NumPy array, so this crate
//! needs no NumPy headers. Errors in scene files become `caustic.SceneError` with the file,
//! line, column and field as attributes.

use caustic::io::{LoadError, SceneError as RustSceneError, scene_toml};
use caustic::render::{RenderError, RenderOptions};
use caustic::scene::Scene as RustScene;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

pyo3::create_exception!(
    caustic,
    SceneError,
    PyValueError,
    "A scene that does not parse or validate: `file`, `line`, `column` (1-based) and `field` \
     (the dotted or XML path of the offending value) say where, `message` what is wrong."
);

/// How often the waiting thread looks at Python's signals while a render runs: Ctrl-C is
/// answered within this long.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// A loaded, validated scene.
#[pyclass(frozen, module = "caustic", name = "Scene")]
struct Scene {
    scene: RustScene,
    /// Where it came from: a file, a built-in scene's name, or `<dict>`.
    source: String,
}

#[pymethods]
impl Scene {
    /// Image width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.scene.camera.width
    }

    /// Image height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.scene.camera.height
    }

    /// Samples per pixel the scene asks for.
    #[getter]
    fn spp(&self) -> u32 {
        self.scene.settings.samples_per_pixel
    }

    /// Caustic photons the scene asks for.
    #[getter]
    fn photons(&self) -> u64 {
        self.scene.settings.photons
    }

    /// Where the scene came from.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// `"whitted"`, `"photon-mapping"` or `"progressive"`.
    #[getter]
    fn integrator(&self) -> &'static str {
        match self.scene.settings.integrator {
            caustic::scene::Integrator::Whitted => "whitted",
            caustic::scene::Integrator::PhotonMapping => "photon-mapping",
            caustic::scene::Integrator::Progressive => "progressive",
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "caustic.Scene({:?}, {}x{}, {} spp, {} photons)",
            self.source,
            self.width(),
            self.height(),
            self.spp(),
            self.photons()
        )
    }
}

/// The Python exception for a scene error, its location as attributes.
fn scene_error(py: Python<'_>, e: &RustSceneError) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let value = err.value(py);
    let located = (|| -> PyResult<()> {
        value.setattr("file", e.file.display().to_string())?;
        value.setattr("line", e.line)?;
        value.setattr("column", e.column)?;
        value.setattr("field", e.field.as_str())?;
        value.setattr("message", e.message.as_str())
    })();
    match located {
        Ok(()) => err,
        Err(other) => other,
    }
}

fn load_error(py: Python<'_>, e: LoadError) -> PyErr {
    match e {
        LoadError::Scene(e) => scene_error(py, &e),
        LoadError::Io { path, source } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(format!("{}: {source}", path.display()))
        }
        LoadError::Io { path, source } => {
            PyOSError::new_err(format!("{}: {source}", path.display()))
        }
        LoadError::NotFound(name) => PyFileNotFoundError::new_err(format!(
            "no scene file or built-in scene named `{name}` (see caustic.builtin_scenes())"
        )),
    }
}

/// Loads a scene file (caustic TOML, or Mitsuba 3 XML by its `.xml` extension), or a built-in
/// scene by name, as `caustic render` does.
#[pyfunction]
fn load_file(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
    let source = path.display().to_string();
    let loaded = if path.exists() {
        caustic::io::load_scene(&path)
    } else if let Some(builtin) = caustic::scenes::find(&source) {
        let file = PathBuf::from(format!("<built-in {}>", builtin.name));
        scene_toml::parse(builtin.source, &file).map_err(LoadError::from)
    } else {
        caustic::io::load_scene(&path)
    };
    let scene = loaded.map_err(|e| load_error(py, e))?;
    Ok(Scene { scene, source })
}

/// Reads a scene from text: `format` is `"xml"` (Mitsuba 3) or `"toml"`; `name` stands for the
/// file in errors, and relative mesh paths are taken from the current directory.
#[pyfunction]
fn load_string(py: Python<'_>, text: &str, format: &str, name: &str) -> PyResult<Scene> {
    let file = Path::new(name);
    let parsed = match format {
        "xml" => caustic::io::mitsuba::parse(text, file),
        "toml" => scene_toml::parse(text, file),
        other => {
            return Err(PyValueError::new_err(format!(
                "format must be \"xml\" or \"toml\", found {other:?}"
            )));
        }
    };
    let scene = parsed.map_err(|e| scene_error(py, &e))?;
    Ok(Scene {
        scene,
        source: name.to_string(),
    })
}

/// The names and one-line summaries of the built-in scenes.
#[pyfunction]
fn builtin_scenes() -> Vec<(&'static str, &'static str)> {
    caustic::scenes::BUILTIN
        .iter()
        .map(|s| (s.name, s.summary))
        .collect()
}

/// Checks an override against the same bounds the command line and scene files use.
fn in_range<T: PartialOrd + Copy + std::fmt::Display + From<u8>>(
    name: &str,
    value: Option<T>,
    max: T,
) -> PyResult<Option<T>> {
    match value {
        Some(v) if v < T::from(1) || v > max => Err(PyValueError::new_err(format!(
            "{name} must be between 1 and {max}, found {v}"
        ))),
        other => Ok(other),
    }
}

/// Renders `scene` and returns `(pixels, height, width, channels, stats_json)`: `pixels` the
/// linear image (the mean of the passes) as native-endian `float32`, row-major from the
/// top-left, RGB interleaved.
///
/// The render runs on its own thread with the GIL released; the calling thread wakes every
/// 50 ms to let Python handle signals. On Ctrl-C it raises `KeyboardInterrupt` at once and sets
/// the render's cancellation flag: the render stops at the end of the pass in flight (the
/// first pass always runs to its end) and its image is dropped.
#[pyfunction]
#[pyo3(signature = (scene, *, spp=None, passes=None, time=None, until=None, seed=None, threads=None, width=None, height=None, photons=None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn render(
    py: Python<'_>,
    scene: &Scene,
    spp: Option<u32>,
    passes: Option<u32>,
    time: Option<f64>,
    until: Option<f64>,
    seed: Option<u64>,
    threads: Option<usize>,
    width: Option<u32>,
    height: Option<u32>,
    photons: Option<u64>,
) -> PyResult<(Py<PyByteArray>, u32, u32, u32, String)> {
    let mut s = scene.scene.clone();
    if let Some(w) = in_range("width", width, scene_toml::MAX_IMAGE_SIZE)? {
        s.camera.width = w;
    }
    if let Some(h) = in_range("height", height, scene_toml::MAX_IMAGE_SIZE)? {
        s.camera.height = h;
    }
    if let Some(n) = in_range("spp", spp, scene_toml::MAX_SAMPLES_PER_PIXEL)? {
        s.settings.samples_per_pixel = n;
    }
    if let Some(p) = photons {
        if p > scene_toml::MAX_PHOTONS {
            return Err(PyValueError::new_err(format!(
                "photons must be at most {}, found {p}",
                scene_toml::MAX_PHOTONS
            )));
        }
        s.settings.photons = p;
    }
    if let Some(seed) = seed {
        s.settings.seed = seed;
    }
    let cancel = Arc::new(AtomicBool::new(false));
    let mut options = RenderOptions::new().cancel(Arc::clone(&cancel));
    if let Some(p) = passes {
        options = options.passes(p);
    }
    if let Some(t) = time {
        let budget = Duration::try_from_secs_f64(t)
            .ok()
            .filter(|d| !d.is_zero())
            .ok_or_else(|| {
                PyValueError::new_err(format!("time must be a number of seconds > 0, found {t}"))
            })?;
        options = options.time(budget);
    }
    if let Some(e) = until {
        options = options.until(e);
    }
    match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(t) => options = options.threads(t),
        None => {}
    }
    options
        .validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;

    let (send, receive) = mpsc::channel();
    std::thread::Builder::new()
        .name("caustic-render".into())
        .spawn(move || {
            // The receiver is gone if Python was interrupted: nothing to hand the image to.
            let _ = send.send(options.render(&s));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("starting the render thread: {e}")))?;
    let mut receive = receive;
    let rendered = loop {
        // The receiver moves to the detached closure and back: it is `Send`, not `Sync`.
        let (got, back) = py.detach(move || (receive.recv_timeout(SIGNAL_POLL), receive));
        receive = back;
        match got {
            Ok(rendered) => break rendered,
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    return Err(interrupt);
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the render thread stopped without an image (a bug: please report it)",
                ));
            }
        }
    };
    let rendered = rendered.map_err(|e| match e {
        RenderError::Options(o) => PyValueError::new_err(o.to_string()),
        other => PyRuntimeError::new_err(other.to_string()),
    })?;

    let image = rendered.image();
    let bytes = rgb_bytes(&image);
    let outcome = &rendered.outcome;
    let mut stats = serde_json::to_value(&outcome.stats)
        .map_err(|e| PyRuntimeError::new_err(format!("encoding the statistics: {e}")))?;
    stats["passes"] = serde_json::json!(rendered.passes());
    stats["stopped"] = serde_json::json!(outcome.stop);
    stats["error_estimate"] = serde_json::json!(rendered.error_estimate());
    stats["radius"] = serde_json::json!(outcome.radius);
    Ok((
        PyByteArray::new(py, &bytes).unbind(),
        image.height,
        image.width,
        3,
        stats.to_string(),
    ))
}

/// Writes `pixels` (native-endian `float32`, `height x width x 3`) to `path` in the format its
/// extension names, as `caustic render` writes its output.
#[pyfunction]
fn save_image(
    pixels: &[u8],
    height: u32,
    width: u32,
    path: PathBuf,
    exposure: f32,
) -> PyResult<()> {
    let count = width as usize * height as usize;
    if pixels.len() != count * 12 {
        return Err(PyValueError::new_err(format!(
            "{} bytes for a {width}x{height} RGB float image",
            pixels.len()
        )));
    }
    let mut image = caustic::film::Image::new(width, height);
    for (p, rgb) in image.pixels.iter_mut().zip(pixels.chunks_exact(12)) {
        let v = |i: usize| f32::from_ne_bytes(rgb[4 * i..4 * i + 4].try_into().unwrap());
        *p = caustic::color::Rgb::new(v(0), v(1), v(2));
    }
    caustic::io::image::write_image(&image, &path, exposure)
        .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))
}

/// Reads an OpenEXR image's RGB channels: `(pixels, height, width)`, the pixels as
/// native-endian `float32`, RGB interleaved.
#[pyfunction]
fn read_exr(py: Python<'_>, path: PathBuf) -> PyResult<(Py<PyByteArray>, u32, u32)> {
    let image = caustic::io::image::read_exr(&path)
        .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    Ok((
        PyByteArray::new(py, &rgb_bytes(&image)).unbind(),
        image.height,
        image.width,
    ))
}

/// The pixels of `image` as native-endian `float32` bytes, RGB interleaved.
fn rgb_bytes(image: &caustic::film::Image) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(image.pixels.len() * 12);
    for p in &image.pixels {
        for v in p.to_array() {
            bytes.extend_from_slice(&v.to_ne_bytes());
        }
    }
    bytes
}

/// The module `caustic._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(load_string, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(save_image, m)?)?;
    m.add_function(wrap_pyfunction!(read_exr, m)?)?;
    Ok(())
}
