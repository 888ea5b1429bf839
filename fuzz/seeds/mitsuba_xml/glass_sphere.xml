<?xml version="1.0" encoding="utf-8"?>
<!-- Glass ball (int_ior 1.5) above a large diffuse floor, lit by a point light
     above and to the side; the camera looks at the caustic on the floor.
     Rendered by Mitsuba 3 `ptracer` (see README.md). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="16"/>

    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="1.0, 3.6, 4.6" target="-0.7, 0.4, 0" up="0, 1, 0"/>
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
        <point name="position" x="1.5" y="4.5" z="0"/>
        <rgb name="intensity" value="30, 30, 30"/>
    </emitter>

    <bsdf type="diffuse" id="floor_white">
        <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
    </bsdf>

    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>

    <!-- Floor: y = 0, 40 x 40, facing +y (rectangles face +z in object space). -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="20"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor_white"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="1.9" z="0"/>
        <float name="radius" value="1"/>
        <ref id="glass"/>
    </shape>
</scene>
