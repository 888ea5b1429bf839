<?xml version="1.0" encoding="utf-8"?>
<!-- A closed diffuse room lit only through a glossy reflector, after Veach's bidirectional
     room: a small spherical area light sits inside an upward-opening rough-aluminium bowl
     (Beckmann, alpha 0.25) in the middle of the room; the bowl throws most of the light onto
     the ceiling, and the room is lit from there. The light reaching the ceiling by the bowl
     (light -> glossy -> diffuse) is what a path tracer finds only by hitting the small light
     after a glossy bounce, and a caustic photon map (delta lobes only) not at all.
     Rendered by Mitsuba 3 `path` (see README.md). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="62"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0.6, 1.3, 1.85" target="-0.1, 1.55, -2" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="256"/>
            <integer name="height" value="256"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="wall">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>
    <bsdf type="diffuse" id="ceiling">
        <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
    </bsdf>
    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.5, 0.4, 0.3"/>
    </bsdf>

    <!-- The room: x and z in [-2, 2], y in [0, 3]; rectangles face +z in object space. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="2" z="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="2" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="3" z="0"/>
        </transform>
        <ref id="ceiling"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <translate x="0" y="1.5" z="-2"/>
        </transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <rotate y="1" angle="180"/>
            <translate x="0" y="1.5" z="2"/>
        </transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2" y="1.5" z="0"/>
        </transform>
        <ref id="wall"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2" y="1.5" z="0"/>
        </transform>
        <ref id="wall"/>
    </shape>

    <!-- The lamp: a bowl of radius 0.35 whose rim is at y = 1.2, open upwards, its inside the
         reflecting side (meshes/bowl.obj: normals inwards), and a light of radius 0.05 in it. -->
    <shape type="obj">
        <string name="filename" value="meshes/bowl.obj"/>
        <transform name="to_world">
            <scale value="0.35"/>
            <translate x="0" y="1.2" z="-0.6"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="1.02" z="-0.6"/>
        <float name="radius" value="0.05"/>
        <emitter type="area">
            <rgb name="radiance" value="150, 150, 150"/>
        </emitter>
    </shape>
</scene>
