<?xml version="1.0" encoding="utf-8"?>
<!-- A spot light shines down on a tilted perfect mirror (disk, conductor "none")
     that throws a reflected spot onto the back wall, and on a floating glass
     cube (int_ior 1.5) that casts a refraction caustic onto the floor; an open
     two-sided diffuse tube stands at the back.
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
            <lookat origin="3.0, 3.5, 6.5" target="-0.4, 0.8, -1.0" up="0, 1, 0"/>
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

    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="0, 5, 3" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="60, 60, 60"/>
        <float name="cutoff_angle" value="32"/>
        <float name="beam_width" value="26"/>
    </emitter>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
    </bsdf>

    <bsdf type="diffuse" id="wall_blue">
        <rgb name="reflectance" value="0.35, 0.45, 0.6"/>
    </bsdf>

    <bsdf type="conductor" id="mirror">
        <string name="material" value="none"/>
    </bsdf>

    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>

    <!-- Floor y = 0, 24 x 24, facing +y. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="12"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- Back wall z = -3, facing +z (no rotation needed). -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="12" y="6" z="1"/>
            <translate x="0" y="0" z="-3"/>
        </transform>
        <ref id="wall_blue"/>
    </shape>

    <!-- Mirror: disk of radius 0.6, its normal (+z in object space) turned by a
         lookat so that the spot's light is reflected onto the back wall. -->
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.6"/>
            <lookat origin="-1.6, 0.8, 0" target="-1.736, 1.837, -0.308" up="1, 0, 0"/>
        </transform>
        <ref id="mirror"/>
    </shape>

    <!-- Open tube (Mitsuba's cylinder has no caps) of radius 0.3 and height 1.6, diffuse on
         both sides (twosided), placed with a 4x4 matrix (row-major, a translation). -->
    <shape type="cylinder">
        <point name="p0" x="0" y="0" z="0"/>
        <point name="p1" x="0" y="1.6" z="0"/>
        <float name="radius" value="0.3"/>
        <transform name="to_world">
            <matrix value="1 0 0 -0.9  0 1 0 0  0 0 1 -2.4  0 0 0 1"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.7, 0.55, 0.3"/>
            </bsdf>
        </bsdf>
    </shape>

    <!-- Glass cube, edge 1.0, tilted and floating 0.4 above the floor. -->
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="25"/>
            <rotate y="1" angle="35"/>
            <translate x="1.3" y="1.2" z="0.2"/>
        </transform>
        <ref id="glass"/>
    </shape>
</scene>
