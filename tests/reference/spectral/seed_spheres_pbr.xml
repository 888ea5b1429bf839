<?xml version="1.0" encoding="utf-8"?>
<!-- The seed scene (shared/SEED.md, two spheres) made physically based:
     green-tinted glass sphere (int_ior 1.25) at (2, 1, -1), radius 4; red diffuse
     sphere at (-12, 2, 4), radius 6.5; floor y = -5; point light at (0, 19, 0).
     The camera is our choice (the paper's camera units do not match the scene).
     Rendered by Mitsuba 3 `ptracer` (see README.md). -->
<!-- A copy of ../seed_spheres_pbr.xml, rendered by Mitsuba 3's spectral variant (llvm_ad_spectral) for
     spectral/seed_spheres_pbr.exr: caustic's spectral mode is compared with it (tests/spectral_vcm.rs). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="16"/>

    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="-1, 20, 40" target="-5, -2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" x="0" y="19" z="0"/>
        <rgb name="intensity" value="1500, 1500, 1500"/>
    </emitter>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="100"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-5" z="0"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="2" y="1" z="-1"/>
        <float name="radius" value="4"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.25"/>
            <float name="ext_ior" value="1.0"/>
            <rgb name="specular_transmittance" value="0.2, 1.0, 0.2"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <point name="center" x="-12" y="2" z="4"/>
        <float name="radius" value="6.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.0, 0.0"/>
        </bsdf>
    </shape>
</scene>
