//! Reading Mitsuba 3's BSDFs: every plugin with its parameters and defaults as Mitsuba has them,
//! and bad input as an error at its element (file, line, column, XML path). The values these
//! materials produce are compared with Mitsuba's own in tests/bsdf_mitsuba.rs.

use caustic::color::Rgb;
use caustic::geometry::Vec2;
use caustic::texture::{ColorValue, ScalarValue};

/// A constant parameter's value.
fn rgb_of(v: &ColorValue) -> Rgb {
    assert!(!v.is_textured());
    v.eval(Vec2::ZERO.into())
}

/// A constant scalar parameter's value.
fn num_of(v: &ScalarValue) -> f32 {
    assert!(!v.is_textured());
    v.eval(Vec2::ZERO.into())
}
use caustic::io::scene::SceneError;
use caustic::io::scene::mitsuba::parse;
use caustic::material::*;
use std::path::Path;

fn scene_with(bsdf: &str) -> String {
    format!(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
    )
}

fn material(bsdf: &str) -> Material {
    let text = scene_with(bsdf);
    let scene = parse(&text, Path::new("test.xml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    scene.material_of(&scene.objects[0]).clone()
}

fn fail(bsdf: &str) -> (SceneError, String) {
    let text = scene_with(bsdf);
    match parse(&text, Path::new("test.xml")) {
        Ok(_) => panic!("the scene loaded:\n{text}"),
        Err(e) => (e, text),
    }
}

/// The error is at the first `needle` in the text, names `field` and says `words`.
fn assert_error(bsdf: &str, needle: &str, field: &str, words: &[&str]) {
    let (e, text) = fail(bsdf);
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in {text}"));
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    assert_eq!((e.line, e.column), (line, column), "position of: {e}");
    assert_eq!(e.field, field, "field of: {e}");
    for w in words {
        assert!(e.message.contains(w), "`{w}` not in: {e}");
    }
}

#[test]
fn every_bsdf_reads_with_mitsubas_defaults() {
    let Material::RoughConductor(c) = material(r#"<bsdf type="roughconductor"/>"#) else {
        panic!()
    };
    assert_eq!(c.distribution.kind, MicrofacetKind::Beckmann);
    assert_eq!(
        (
            num_of(&c.distribution.alpha_u),
            num_of(&c.distribution.alpha_v)
        ),
        (0.1, 0.1)
    );
    assert!(c.distribution.sample_visible);
    assert_eq!(
        (rgb_of(&c.eta), rgb_of(&c.k)),
        (Rgb::ZERO, Rgb::ONE),
        "material none: a perfect mirror"
    );

    let Material::RoughDielectric(d) = material(r#"<bsdf type="roughdielectric"/>"#) else {
        panic!()
    };
    assert!((d.eta - 1.5046 / 1.000277).abs() < 1e-6, "bk7 in air");

    let Material::Plastic(p) = material(r#"<bsdf type="plastic"/>"#) else {
        panic!()
    };
    assert_eq!(rgb_of(&p.diffuse_reflectance), Rgb::splat(0.5));
    assert!(
        (p.eta - 1.49 / 1.000277).abs() < 1e-6,
        "polypropylene in air"
    );
    assert!(!p.nonlinear);

    let Material::RoughPlastic(p) = material(r#"<bsdf type="roughplastic"/>"#) else {
        panic!()
    };
    assert_eq!(p.distribution.kind, MicrofacetKind::Beckmann);
    assert_eq!(p.distribution.alpha_u, 0.1);

    let Material::ThinDielectric(t) = material(r#"<bsdf type="thindielectric"/>"#) else {
        panic!()
    };
    assert!((t.eta - 1.5046 / 1.000277).abs() < 1e-6);

    let Material::Principled(p) = material(r#"<bsdf type="principled"/>"#) else {
        panic!()
    };
    assert_eq!(rgb_of(&p.base_color), Rgb::splat(0.5));
    assert_eq!(num_of(&p.roughness), 0.5);
    assert!(
        (p.eta - 1.5).abs() < 2e-3,
        "specular 0.5 is η ≈ 1.5: {}",
        p.eta
    );
    assert_eq!(p.has, PrincipledParts::default());

    let Material::Mask(m) = material(r#"<bsdf type="mask"><bsdf type="diffuse"/></bsdf>"#) else {
        panic!()
    };
    assert_eq!(num_of(&m.opacity), 0.5);
}

#[test]
fn parameters_read_as_mitsuba_names_them() {
    let Material::RoughConductor(c) = material(
        r#"<bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="GGX"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.3"/>
            <boolean name="sample_visible" value="false"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
        </bsdf>"#,
    ) else {
        panic!()
    };
    assert_eq!(c.distribution.kind, MicrofacetKind::Ggx);
    assert_eq!(
        (
            num_of(&c.distribution.alpha_u),
            num_of(&c.distribution.alpha_v)
        ),
        (0.05, 0.3)
    );
    assert!(!c.distribution.sample_visible);
    // Mitsuba 3.9.1's Au in RGB: η (0.143036, 0.375307, 1.44205), k (3.983, 2.38556, 1.60336).
    assert!(
        (rgb_of(&c.eta) - Rgb::new(0.143_036, 0.375_307, 1.442_05))
            .abs()
            .max_element()
            < 1e-5
    );
    assert!(
        (rgb_of(&c.k) - Rgb::new(3.983, 2.385_56, 1.603_36))
            .abs()
            .max_element()
            < 1e-4
    );
    assert_eq!(rgb_of(&c.specular_reflectance), Rgb::new(0.9, 0.8, 0.7));

    let Material::Conductor(c) = material(
        r#"<bsdf type="conductor"><spectrum name="eta" value="400:0.2, 700:0.3"/>
           <rgb name="k" value="3, 2.5, 2"/></bsdf>"#,
    ) else {
        panic!()
    };
    let (eta, k) = c.complex_ior.unwrap();
    let (eta, k) = (rgb_of(&eta), rgb_of(&k));
    assert_eq!(k, Rgb::new(3.0, 2.5, 2.0));
    assert!(eta.min_element() > 0.0, "{eta}");

    let Material::RoughDielectric(d) = material(
        r#"<bsdf type="roughdielectric"><string name="int_ior" value="water"/>
           <float name="ext_ior" value="1.1"/><float name="alpha" value="0.3"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!((d.eta - 1.333 / 1.1).abs() < 1e-6);

    let Material::Principled(p) = material(
        r#"<bsdf type="principled"><float name="metallic" value="0.7"/>
           <float name="spec_trans" value="0.4"/><float name="clearcoat" value="0"/>
           <float name="eta" value="1.33"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!(p.has.metallic && p.has.spec_trans && !p.has.clearcoat);
    assert_eq!(p.eta, 1.33);

    // A wavelength:value reflectance, as Mitsuba's RGB variants convert it (under D65).
    let Material::Diffuse(d) = material(
        r#"<bsdf type="diffuse"><spectrum name="reflectance" value="400:0.5, 500:0.8, 600:0.2, 700:0.1"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!(
        (rgb_of(&d.reflectance) - Rgb::new(0.025_279, 0.568_817, 0.683_069))
            .abs()
            .max_element()
            < 1e-5,
        "{:?}",
        d.reflectance
    );
}

#[test]
fn nested_bsdfs_blend_mask_and_take_sides() {
    let Material::Blend(b) = material(
        r#"<bsdf type="blendbsdf"><float name="weight" value="0.25"/>
           <bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert_eq!(num_of(&b.weight), 0.25);
    assert!(matches!(b.first, Material::Diffuse(_)));
    assert!(matches!(b.second, Material::RoughConductor(_)));

    let Material::TwoSided(t) =
        material(r#"<bsdf type="twosided"><bsdf type="diffuse"/><bsdf type="plastic"/></bsdf>"#)
    else {
        panic!()
    };
    assert!(matches!(t.front, Material::Diffuse(_)));
    assert!(matches!(t.back, Material::Plastic(_)));

    // One material on both sides: a rough conductor, or a diffuse one flagged two-sided.
    let Material::TwoSided(t) =
        material(r#"<bsdf type="twosided"><bsdf type="roughconductor"/></bsdf>"#)
    else {
        panic!()
    };
    assert_eq!(t.front, t.back);
    assert!(matches!(
        material(r#"<bsdf type="twosided"><bsdf type="diffuse"/></bsdf>"#),
        Material::Diffuse(Diffuse {
            two_sided: true,
            ..
        })
    ));
}

#[test]
fn bad_bsdfs_are_errors_at_their_element() {
    assert_error(
        r#"<bsdf type="roughconductor"><string name="material" value="Aux"/></bsdf>"#,
        "Aux\"",
        "scene/shape/bsdf/string[@name='material']",
        &["unknown conductor \"Aux\"", "did you mean `Au`"],
    );
    assert_error(
        r#"<bsdf type="conductor"><string name="material" value="Cu"/><float name="eta" value="1"/></bsdf>"#,
        "1\"/></bsdf>",
        "scene/shape/bsdf/float[@name='eta']",
        &["either `material`", "not both"],
    );
    assert_error(
        r#"<bsdf type="roughconductor"><float name="alpha" value="0.1"/><float name="alpha_u" value="0.2"/></bsdf>"#,
        "<float name=\"alpha\"",
        "scene/shape/bsdf/float[@name='alpha']",
        &["either `alpha`"],
    );
    assert_error(
        r#"<bsdf type="roughdielectric"><float name="alpha_u" value="0.2"/></bsdf>"#,
        "<float name=\"alpha_u\"",
        "scene/shape/bsdf/float[@name='alpha_u']",
        &["needs `alpha_v`"],
    );
    assert_error(
        r#"<bsdf type="roughplastic"><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.3"/></bsdf>"#,
        "<float name=\"alpha_u\"",
        "scene/shape/bsdf/float[@name='alpha_u']",
        &["anisotropic"],
    );
    assert_error(
        r#"<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>"#,
        "phong\"",
        "scene/shape/bsdf/string[@name='distribution']",
        &["unknown distribution \"phong\"", "\"ggx\""],
    );
    assert_error(
        r#"<bsdf type="roughdielectric"><float name="int_ior" value="1.2"/><float name="ext_ior" value="1.2"/></bsdf>"#,
        "1.2\"/><float name=\"ext_ior\"",
        "scene/shape/bsdf/float[@name='int_ior']",
        &["must differ"],
    );
    assert_error(
        r#"<bsdf type="blendbsdf"><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
        "<bsdf type=\"blendbsdf\"",
        "scene/shape/bsdf/float[@name='weight']",
        &["needs its `weight`"],
    );
    assert_error(
        r#"<bsdf type="blendbsdf"><float name="weight" value="1.5"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
        "1.5\"",
        "scene/shape/bsdf/float[@name='weight']",
        &["in [0, 1]"],
    );
    assert_error(
        r#"<bsdf type="mask"><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
        "<bsdf type=\"diffuse\"/></bsdf>",
        "scene/shape/bsdf/bsdf[2]",
        &["a second"],
    );
    assert_error(
        r#"<bsdf type="twosided"><bsdf type="roughdielectric"/></bsdf>"#,
        "<bsdf type=\"roughdielectric\"",
        "scene/shape/bsdf/bsdf",
        &["transmits"],
    );
    assert_error(
        r#"<bsdf type="principled"><float name="eta" value="1.4"/><float name="specular" value="0.3"/></bsdf>"#,
        "0.3\"",
        "scene/shape/bsdf/float[@name='specular']",
        &["either `eta` or `specular`"],
    );
    assert_error(
        r#"<bsdf type="principled"><float name="metallic" value="1.5"/></bsdf>"#,
        "1.5\"",
        "scene/shape/bsdf/float[@name='metallic']",
        &["in [0, 1]"],
    );
    assert_error(
        r#"<bsdf type="diffuse"><spectrum name="reflectance" value="500:0.5, 400:0.8"/></bsdf>"#,
        "500:0.5",
        "scene/shape/bsdf/spectrum[@name='reflectance']",
        &["increasing order"],
    );
    assert_error(
        r#"<bsdf type="diffuse"><spectrum name="reflectance" filename="missing.spd"/></bsdf>"#,
        "missing.spd",
        "scene/shape/bsdf/spectrum[@name='reflectance']",
        &["cannot find the file", "missing.spd"],
    );
    assert_error(
        r#"<bsdf type="plastic"><float name="alpha" value="0.1"/></bsdf>"#,
        "<float name=\"alpha\"",
        "scene/shape/bsdf/float[@name='alpha']",
        &["unknown parameter `alpha`"],
    );
}

#[test]
fn textures_on_bsdf_parameters() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference");
    let scene = |bsdf: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<path value=\"{dir}\"/>\n<sensor type=\"perspective\"/>\n\
             <texture type=\"checkerboard\" id=\"checks\"><float name=\"color0\" value=\"0.1\"/></texture>\n\
             <shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
        )
    };
    let read = |bsdf: &str| {
        let text = scene(bsdf);
        let s = parse(&text, Path::new("test.xml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
        s.material_of(&s.objects[0]).clone()
    };
    // A nested bitmap, found through the <path>, and a referenced checkerboard.
    let Material::RoughConductor(c) = read(
        r#"<bsdf type="roughconductor">
            <texture type="bitmap" name="specular_reflectance"><string name="filename" value="textures/rgb8.png"/></texture>
            <ref name="alpha" id="checks"/>
        </bsdf>"#,
    ) else {
        panic!()
    };
    assert!(c.specular_reflectance.is_textured() && c.distribution.alpha_u.is_textured());
    let m = read(r#"<bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>"#);
    assert!(m.needs_surface());

    // Bad input, each an error at its element.
    let fail = |bsdf: &str| {
        let text = scene(bsdf);
        match parse(&text, Path::new("test.xml")) {
            Ok(_) => panic!("loaded:\n{text}"),
            Err(e) => e,
        }
    };
    let e = fail(
        r#"<bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="nowhere.png"/></texture></bsdf>"#,
    );
    assert_eq!(
        e.field, "scene/shape/bsdf/texture[@name='reflectance']/string[@name='filename']",
        "{e}"
    );
    assert!(
        e.message.contains("cannot find the file") && e.message.contains("nowhere.png"),
        "{e}"
    );
    assert_eq!(e.line, 6, "{e}");
    // Parameters Mitsuba takes a number for refuse a texture.
    for (bsdf, field) in [
        (
            r#"<bsdf type="roughplastic"><ref name="alpha" id="checks"/></bsdf>"#,
            "scene/shape/bsdf/ref[@name='alpha']",
        ),
        (
            r#"<bsdf type="dielectric"><ref name="int_ior" id="checks"/></bsdf>"#,
            "scene/shape/bsdf/ref[@name='int_ior']",
        ),
        (
            r#"<bsdf type="principled"><texture type="checkerboard" name="eta"/></bsdf>"#,
            "scene/shape/bsdf/texture[@name='eta']",
        ),
    ] {
        let e = fail(bsdf);
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains("found <texture>"), "{e}");
    }
    // A texture without a name is no parameter.
    let e = fail(r#"<bsdf type="diffuse"><texture type="checkerboard"/></bsdf>"#);
    assert!(e.message.contains("needs a `name`"), "{e}");
    let e = fail(r#"<bsdf type="diffuse"><texture type="noise" name="reflectance"/></bsdf>"#);
    assert!(e.message.contains("unknown texture type \"noise\""), "{e}");
}

#[test]
fn normal_and_bump_maps_read_as_mitsuba_writes_them() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/reference");
    let scene = |bsdf: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<path value=\"{dir}\"/>\n<sensor type=\"perspective\"/>\n\
             <texture type=\"bitmap\" id=\"heights\"><string name=\"filename\" value=\"textures/heights8.png\"/></texture>\n\
             <shape type=\"sphere\">\n{bsdf}\n</shape>\n</scene>\n"
        )
    };
    let read = |bsdf: &str| {
        let text = scene(bsdf);
        let s = parse(&text, Path::new("test.xml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
        s.material_of(&s.objects[0]).clone()
    };
    // Mitsuba's documentation's forms: the normal map by name, the height field nested with
    // any name, or none, or referenced; Mitsuba's defaults.
    let Material::NormalMap(n) = read(
        r#"<bsdf type="normalmap">
            <texture name="normalmap" type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="textures/normals8.png"/></texture>
            <bsdf type="roughplastic"/>
        </bsdf>"#,
    ) else {
        panic!()
    };
    assert!(matches!(n.material, Material::RoughPlastic(_)));
    assert_eq!(n.options, PerturbOptions::default());
    assert!(n.options.flip_invalid_normals && n.options.shadowing);
    for texture in [
        r#"<texture name="arbitrary" type="bitmap"><string name="filename" value="textures/heights8.png"/></texture>"#,
        r#"<texture type="bitmap"><string name="filename" value="textures/heights8.png"/></texture>"#,
        r#"<ref id="heights"/>"#,
        r#"<ref name="bumpmap" id="heights"/>"#,
    ] {
        let Material::BumpMap(b) = read(&format!(
            r#"<bsdf type="bumpmap">{texture}<float name="scale" value="0.25"/><boolean name="use_shadowing_function" value="false"/><bsdf type="diffuse"/></bsdf>"#
        )) else {
            panic!("{texture}")
        };
        assert_eq!(b.scale, 0.25);
        assert!(!b.options.shadowing && b.options.flip_invalid_normals);
        assert!(matches!(b.material, Material::Diffuse(_)));
    }
    let m = read(
        r#"<bsdf type="twosided"><bsdf type="bumpmap"><ref id="heights"/><bsdf type="diffuse"/></bsdf></bsdf>"#,
    );
    assert!(m.two_sided() && m.needs_surface(), "{m:?}");

    // Bad input, each an error at its element.
    let fail = |bsdf: &str| {
        let text = scene(bsdf);
        match parse(&text, Path::new("test.xml")) {
            Ok(_) => panic!("loaded:\n{text}"),
            Err(e) => e,
        }
    };
    let cases: &[(&str, &str, &str)] = &[
        (
            r#"<bsdf type="normalmap"><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/texture[@name='normalmap']",
            "needs its `normalmap`",
        ),
        (
            r#"<bsdf type="normalmap"><rgb name="normalmap" value="0.5, 0.5, 1"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/rgb[@name='normalmap']",
            "must be a <texture>",
        ),
        (
            r#"<bsdf type="normalmap"><ref name="normalmap" id="heights"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/ref[@name='normalmap']",
            "must be an RGB",
        ),
        (
            r#"<bsdf type="normalmap"><texture name="normalmap" type="checkerboard"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/texture[@name='normalmap']",
            "must be an RGB",
        ),
        (
            r#"<bsdf type="normalmap"><texture name="normalmap" type="bitmap"><string name="filename" value="textures/normals8.png"/></texture></bsdf>"#,
            "scene/shape/bsdf",
            "needs the <bsdf>",
        ),
        (
            r#"<bsdf type="normalmap"><texture name="normalmap" type="bitmap"><string name="filename" value="textures/no_such_map.png"/></texture><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/texture[@name='normalmap']/string[@name='filename']",
            "no_such_map.png",
        ),
        (
            r#"<bsdf type="bumpmap"><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf",
            "needs a nested <texture>",
        ),
        (
            r#"<bsdf type="bumpmap"><texture type="checkerboard"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/texture",
            "only a \"bitmap\" has",
        ),
        (
            r#"<bsdf type="bumpmap"><ref id="heights"/><ref id="heights"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/ref[2]",
            "this is a second",
        ),
        (
            r#"<bsdf type="bumpmap"><ref id="heights"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/bsdf[2]",
            "this is a second",
        ),
        (
            r#"<bsdf type="bumpmap"><ref id="heights"/><float name="strength" value="2"/><bsdf type="diffuse"/></bsdf>"#,
            "scene/shape/bsdf/float[@name='strength']",
            "unknown parameter `strength`",
        ),
    ];
    for (bsdf, field, words) in cases {
        let e = fail(bsdf);
        assert_eq!(&e.field, field, "{e}");
        assert!(e.message.contains(words), "`{words}` not in: {e}");
        assert_eq!(e.line, 6, "{e}");
    }
}

#[test]
fn principledthin_reads_as_mitsuba_names_it() {
    let Material::PrincipledThin(p) = material(r#"<bsdf type="principledthin"/>"#) else {
        panic!()
    };
    assert_eq!(rgb_of(&p.base_color), Rgb::splat(0.5));
    assert_eq!(num_of(&p.roughness), 0.5);
    assert_eq!(num_of(&p.eta), 1.5);
    assert_eq!(p.has, ThinParts::default());
    assert_eq!(p.rates, ThinSamplingRates::default());

    // Mitsuba's documentation example; a part given as 0 stays off.
    let Material::PrincipledThin(p) = material(
        r#"<bsdf type="principledthin">
            <rgb name="base_color" value="0.7,0.1,0.1 "/>
            <float name="roughness" value="0.15"/><float name="spec_tint" value="0.1"/>
            <float name="anisotropic" value="0.5"/><float name="spec_trans" value="0.8"/>
            <float name="diff_trans" value="0.3"/><float name="eta" value="1.33"/>
            <float name="sheen" value="0"/>
            <float name="diffuse_transmittance_sampling_rate" value="2"/>
        </bsdf>"#,
    ) else {
        panic!()
    };
    assert_eq!(rgb_of(&p.base_color), Rgb::new(0.7, 0.1, 0.1));
    assert!(p.has.spec_tint && p.has.anisotropic && p.has.spec_trans && p.has.diff_trans);
    assert!(!p.has.sheen && !p.has.sheen_tint && !p.has.flatness);
    assert_eq!((num_of(&p.diff_trans), num_of(&p.eta)), (0.3, 1.33));
    assert_eq!(p.rates.diff_trans, 2.0);
    assert_eq!(p.rates.spec_reflect, 1.0);

    // Textures (Mitsuba's test_texturedprincipledthin.xml: a checkerboard `diff_trans` of 0.4
    // and 1.4) switch their parts on.
    let Material::PrincipledThin(p) = material(
        r#"<bsdf type="principledthin">
            <texture name="diff_trans" type="checkerboard">
                <float name="color0" value="0.4"/><float name="color1" value="1.4"/>
            </texture>
            <texture name="sheen" type="checkerboard"/>
        </bsdf>"#,
    ) else {
        panic!()
    };
    assert!(p.has.diff_trans && p.has.sheen && p.diff_trans.is_textured());
    let values = [0.1, 0.3, 0.6, 0.9].map(|u| p.diff_trans.eval(Vec2::new(u, 0.1).into()));
    assert!(values.contains(&0.4) && values.contains(&1.4), "{values:?}");

    assert_error(
        r#"<bsdf type="principledthin"><float name="diff_trans" value="2.5"/></bsdf>"#,
        "2.5\"",
        "scene/shape/bsdf/float[@name='diff_trans']",
        &["in [0, 2]"],
    );
    assert_error(
        r#"<bsdf type="principledthin"><float name="spec_trans" value="1.2"/></bsdf>"#,
        "1.2\"",
        "scene/shape/bsdf/float[@name='spec_trans']",
        &["in [0, 1]"],
    );
    assert_error(
        r#"<bsdf type="principledthin"><float name="eta" value="0"/></bsdf>"#,
        "0\"/></bsdf>",
        "scene/shape/bsdf/float[@name='eta']",
        &["greater than 0"],
    );
    assert_error(
        r#"<bsdf type="principledthin"><float name="specular_reflectance_sampling_rate" value="0"/><float name="specular_transmittance_sampling_rate" value="0"/><float name="diffuse_reflectance_sampling_rate" value="0"/><float name="diffuse_transmittance_sampling_rate" value="0"/></bsdf>"#,
        "0\"/><float name=\"diffuse_transmittance",
        "scene/shape/bsdf/float[@name='diffuse_reflectance_sampling_rate']",
        &["all 0"],
    );
}
