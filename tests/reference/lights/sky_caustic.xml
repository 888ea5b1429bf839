<?xml version="1.0" encoding="utf-8"?>
<!-- A glass ball and a diffuse ball on a diffuse floor under the environment map sky.exr,
     whose small bright "sun" throws the glass ball's caustic onto the floor: the photons of
     an environment light, through caustic's entry disc. The environment itself is hidden.
     Rendered by Mitsuba 3 `path` (tests/reference/make_references.sh): Mitsuba's `ptracer`
     renders this scene's diffuse surfaces 3.5 % darker than its own `path` does (measured
     2026-12-16, Mitsuba 3.9.1, llvm_ad_rgb), while `path` agrees with caustic and with a
     numerical integral of the map's irradiance on a bare floor; the sun is a texel wide, so
     `path` finds its caustic too, slowly. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>
    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
        <boolean name="hide_emitters" value="true"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0.4, 2.6, 4.2" target="0.35, 0.25, -0.3" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
        <float name="scale" value="0.5"/>
        <transform name="to_world">
            <rotate y="1" angle="20"/>
        </transform>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.8" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.3" y="0.4" z="-0.6"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
        </bsdf>
    </shape>
</scene>
