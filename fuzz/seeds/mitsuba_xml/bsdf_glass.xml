<?xml version="1.0" encoding="utf-8"?>
<!-- Frosted glass and a window pane under a square area light: a rough glass sphere
     (roughdielectric, GGX alpha 0.15, bk7) throws a soft caustic into its shadow on the
     floor; a thin tinted pane (thindielectric, specular_transmittance 0.6, 0.8, 1) stands
     beside it and casts a bluish shadow. Rendered by Mitsuba 3 `ptracer` (see README.md):
     the pane, a delta-only surface, is black where the camera sees it directly. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="10"/>

    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0.5, 3.4, 5.2" target="0, 0.3, -0.3" up="0, 1, 0"/>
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

    <shape type="rectangle"> <!-- floor y = 0, faces +y -->
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>

    <!-- Light: 1 x 1 square at y = 3.5 above the sphere, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6" y="3.5" z="-0.4"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="30, 30, 30"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.3" y="0.8" z="0"/>
        <float name="radius" value="0.8"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>

    <!-- Pane: 1.2 x 1.6, standing at x = 1.4, turned towards the light. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.8" z="1"/>
            <rotate y="1" angle="-60"/>
            <translate x="1.4" y="0.8" z="-0.2"/>
        </transform>
        <bsdf type="thindielectric">
            <rgb name="specular_transmittance" value="0.6, 0.8, 1.0"/>
        </bsdf>
    </shape>
</scene>
