//! `caustic._native`: the Rust half of the `caustic` Python package.
//!
//! A thin layer over the library: scenes are loaded by the same readers as the command line's
//! (`caustic::io`), rendered by `caustic::render::render` with the GIL released, and handed
//! back as raw `float32` bytes that `caustic/__init__.py` views as a NumPy array, so this crate
//! needs no NumPy headers. Errors in scene files become `caustic.SceneError` with the file,
//! line, column and field as attributes.

use caustic::film::{Layer, LayerKind, LayerPixels};
use caustic::io::scene::{LoadError, SceneError as RustSceneError, toml as scene_toml};
use caustic::render::{RenderError, RenderOptions};
use caustic::scene::{Integrator, Scene as RustScene};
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

    /// `"whitted"`, `"photon-mapping"`, `"progressive"` or `"vcm"`.
    #[getter]
    fn integrator(&self) -> &'static str {
        match self.scene.settings.integrator {
            Integrator::Whitted => "whitted",
            Integrator::PhotonMapping => "photon-mapping",
            Integrator::Progressive => "progressive",
            Integrator::Vcm => "vcm",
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
        caustic::io::scene::load_scene(&path)
    } else if let Some(builtin) = caustic::scenes::find(&source) {
        let file = PathBuf::from(format!("<built-in {}>", builtin.name));
        scene_toml::parse(builtin.source, &file).map_err(LoadError::from)
    } else {
        caustic::io::scene::load_scene(&path)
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
        "xml" => caustic::io::scene::mitsuba::parse(text, file),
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

/// The render layers' names, in the order they are rendered (`caustic.LAYERS`).
#[pyfunction]
fn layer_names() -> Vec<&'static str> {
    LayerKind::ALL.iter().map(|k| k.name()).collect()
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

/// Renders `scene` and returns `(pixels, height, width, channels, stats_json, layers)`:
/// `pixels` the linear image (the mean of the passes) as native-endian `float32`, row-major
/// from the top-left, RGB interleaved; `layers` the render layers `layers` names (a layer's
/// name or `all` each; progressive and vcm integrators only), `None` without `layers`.
///
/// The render runs on its own thread with the GIL released; the calling thread wakes every
/// 50 ms to let Python handle signals. On Ctrl-C it raises `KeyboardInterrupt` at once and sets
/// the render's cancellation flag: the render stops at the end of the pass in flight (the
/// first pass always runs to its end) and its image is dropped.
#[pyfunction]
#[pyo3(signature = (scene, *, spp=None, passes=None, time=None, until=None, seed=None, threads=None, width=None, height=None, photons=None, layers=None))]
#[allow(clippy::too_many_arguments)]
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
    layers: Option<Vec<String>>,
) -> PyResult<Rendered> {
    let mut s = scene.scene.clone();
    // Layers only when asked for here: a scene file's `[render] layers` is for the command
    // line's output file, and the return value must not change with the scene.
    s.settings.layers = match &layers {
        None => Vec::new(),
        Some(names) => {
            let kinds = LayerKind::from_names(names.iter().map(String::as_str))
                .map_err(|e| PyValueError::new_err(format!("layers: {e}")))?;
            if !kinds.is_empty()
                && !matches!(
                    s.settings.integrator,
                    Integrator::Progressive | Integrator::Vcm
                )
            {
                return Err(PyValueError::new_err(format!(
                    "layers: only the progressive and vcm integrators render layers, and {} uses {:?} \
                     (a TOML scene asks for it with integrator = \"progressive\" in [render])",
                    scene.source,
                    scene.integrator()
                )));
            }
            kinds
        }
    };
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
    let layers = layers.map(|_| {
        rendered
            .layers()
            .iter()
            .map(|l| {
                let bytes = PyByteArray::new(py, &layer_bytes(&l.pixels)).unbind();
                (l.name.clone(), bytes, l.pixels.channels() as u32)
            })
            .collect()
    });
    let outcome = &rendered.outcome;
    let mut stats = serde_json::to_value(&outcome.stats)
        .map_err(|e| PyRuntimeError::new_err(format!("encoding the statistics: {e}")))?;
    stats["passes"] = serde_json::json!(rendered.passes());
    stats["stopped"] = serde_json::json!(outcome.stop);
    stats["error_estimate"] = serde_json::json!(rendered.error_estimate());
    stats["bias_estimate"] = serde_json::json!(rendered.bias_estimate());
    stats["radius"] = serde_json::json!(outcome.radius);
    Ok((
        PyByteArray::new(py, &bytes).unbind(),
        image.height,
        image.width,
        3,
        stats.to_string(),
        layers,
    ))
}

/// A render layer as Python receives it: its name, its pixels as native-endian `float32`
/// (channels interleaved, row-major from the top-left) and its channel count (3, or 1 for
/// `depth`).
type LayerBytes = (String, Py<PyByteArray>, u32);

/// What [`render`] returns: pixels, height, width, channels, the statistics as JSON, layers.
type Rendered = (
    Py<PyByteArray>,
    u32,
    u32,
    u32,
    String,
    Option<Vec<LayerBytes>>,
);

/// Writes `pixels` (native-endian `float32`, `height x width x 3`) to `path` in the format its
/// extension names, as `caustic render` writes its output; `layers` (name, `float32` bytes,
/// channels 3 or 1) go into an OpenEXR file as `NAME.R`/`.G`/`.B` or `NAME.Y`.
#[pyfunction]
#[pyo3(signature = (pixels, height, width, path, exposure, layers=Vec::new()))]
fn save_image(
    pixels: &[u8],
    height: u32,
    width: u32,
    path: PathBuf,
    exposure: f32,
    layers: Vec<(String, Vec<u8>, u32)>,
) -> PyResult<()> {
    let count = width as usize * height as usize;
    let floats = |bytes: &[u8], channels: usize, what: &str| -> PyResult<Vec<f32>> {
        if bytes.len() != count * channels * 4 {
            return Err(PyValueError::new_err(format!(
                "{what}: {} bytes for a {width}x{height} float image of {channels} channels",
                bytes.len()
            )));
        }
        Ok(bytes
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect())
    };
    let rgb = |values: Vec<f32>| -> Vec<caustic::color::Rgb> {
        values
            .chunks_exact(3)
            .map(|c| caustic::color::Rgb::new(c[0], c[1], c[2]))
            .collect()
    };
    let image = caustic::film::Image {
        width,
        height,
        pixels: rgb(floats(pixels, 3, "image")?),
    };
    let mut written = Vec::with_capacity(layers.len());
    for (name, bytes, channels) in layers {
        if !Layer::valid_name(&name) || written.iter().any(|l: &Layer| l.name == name) {
            return Err(PyValueError::new_err(format!(
                "layers: {name:?} is repeated or not a layer name (ASCII letters, digits and _)"
            )));
        }
        let pixels = match channels {
            3 => LayerPixels::Rgb(rgb(floats(&bytes, 3, &name)?)),
            1 => LayerPixels::Y(floats(&bytes, 1, &name)?),
            n => {
                return Err(PyValueError::new_err(format!(
                    "layers: {name} has {n} channels; a layer has 3 or 1"
                )));
            }
        };
        written.push(Layer { name, pixels });
    }
    if !written.is_empty()
        && caustic::io::image::ImageFormat::from_path(&path).ok()
            != Some(caustic::io::image::ImageFormat::Exr)
    {
        return Err(PyValueError::new_err(format!(
            "{}: layers need an .exr path (a PNG or PFM holds the image only)",
            path.display()
        )));
    }
    caustic::io::image::write_layers(&image, &written, &[], &path, exposure)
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

/// Reads an OpenEXR image with its render layers (the `NAME.R/.G/.B` and `NAME.Y` channels):
/// `(pixels, height, width, layers)` as [`read_exr`] and [`render`] give them.
#[pyfunction]
fn read_exr_layers(
    py: Python<'_>,
    path: PathBuf,
) -> PyResult<(Py<PyByteArray>, u32, u32, Vec<LayerBytes>)> {
    let read = caustic::io::image::read_exr_layers(&path)
        .map_err(|e| PyOSError::new_err(format!("{}: {e}", path.display())))?;
    let layers = read
        .layers
        .iter()
        .map(|l| {
            let bytes = PyByteArray::new(py, &layer_bytes(&l.pixels)).unbind();
            (l.name.clone(), bytes, l.pixels.channels() as u32)
        })
        .collect();
    Ok((
        PyByteArray::new(py, &rgb_bytes(&read.image)).unbind(),
        read.image.height,
        read.image.width,
        layers,
    ))
}

/// The pixels of `image` as native-endian `float32` bytes, RGB interleaved.
fn rgb_bytes(image: &caustic::film::Image) -> Vec<u8> {
    float_bytes(image.pixels.iter().flat_map(|p| p.to_array()))
}

/// A layer's pixels as native-endian `float32` bytes, channels interleaved.
fn layer_bytes(pixels: &LayerPixels) -> Vec<u8> {
    match pixels {
        LayerPixels::Rgb(p) => float_bytes(p.iter().flat_map(|p| p.to_array())),
        LayerPixels::Y(v) => float_bytes(v.iter().copied()),
    }
}

fn float_bytes(values: impl Iterator<Item = f32>) -> Vec<u8> {
    values.flat_map(f32::to_ne_bytes).collect()
}

/// The module `caustic._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(load_file, m)?)?;
    m.add_function(wrap_pyfunction!(load_string, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(layer_names, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(save_image, m)?)?;
    m.add_function(wrap_pyfunction!(read_exr, m)?)?;
    m.add_function(wrap_pyfunction!(read_exr_layers, m)?)?;
    Ok(())
}
