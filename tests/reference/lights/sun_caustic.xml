<?xml version="1.0" encoding="utf-8"?>
<!-- A glass ball on a diffuse floor in parallel light (a directional "sun", irradiance 3)
     with a dim constant sky (radiance 0.1): the sun's caustic under the ball, the sky's soft
     light everywhere. The sky is hidden (ptracer). Rendered by Mitsuba 3 `ptracer`
     (tests/reference/make_references.sh). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>
    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
        <boolean name="hide_emitters" value="true"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.8, 4" target="0.2, 0.2, -0.2" up="0, 1, 0"/>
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
    <emitter type="directional">
        <vector name="direction" x="0.5" y="-1" z="-0.35"/>
        <rgb name="irradiance" value="3, 2.8, 2.5"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.08, 0.1, 0.14"/>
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
</scene>
