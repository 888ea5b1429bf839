<?xml version="1.0" encoding="utf-8"?>
<!-- A small closed room (2.4 x 1.6 x 2.4) of diffuse walls, red left, green right,
     with a square area light under the ceiling near the back-left corner and a glass
     sphere (int_ior 1.5) resting on the floor; the light comes in obliquely so that
     the caustic lands beside the sphere, where the camera sees it. The camera is
     inside the room, in front of the front wall. Indirect light matters here.
     Rendered by Mitsuba 3 `ptracer` (see README.md). -->
<!-- A copy of ../cornell_caustic.xml, rendered by Mitsuba 3's spectral variant (llvm_ad_spectral) for
     spectral/cornell_caustic.exr: caustic's spectral mode is measured against it (BENCHMARKS.md). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>

    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="75"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0.3, 1.05, 1.15" target="0.1, 0.4, -0.6" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.75, 0.75, 0.75"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>
    <bsdf type="dielectric" id="glass">
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>

    <!-- Room: x in [-1.2, 1.2], y in [0, 1.6], z in [-1.2, 1.2]; every wall faces inwards
         (a rectangle spans [-1, 1]^2 in object space and faces +z). -->
    <shape type="rectangle"> <!-- floor y = 0, faces +y -->
        <transform name="to_world">
            <scale x="1.2" y="1.2" z="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- ceiling y = 1.6, faces -y -->
        <transform name="to_world">
            <scale x="1.2" y="1.2" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="1.6" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- back wall z = -1.2, faces +z -->
        <transform name="to_world">
            <scale x="1.2" y="0.8" z="1"/>
            <translate x="0" y="0.8" z="-1.2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- front wall z = 1.2 (behind the camera), faces -z -->
        <transform name="to_world">
            <scale x="1.2" y="0.8" z="1"/>
            <rotate y="1" angle="180"/>
            <translate x="0" y="0.8" z="1.2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- left wall x = -1.2, faces +x -->
        <transform name="to_world">
            <scale x="1.2" y="0.8" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-1.2" y="0.8" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle"> <!-- right wall x = 1.2, faces -x -->
        <transform name="to_world">
            <scale x="1.2" y="0.8" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="1.2" y="0.8" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- Area light: 0.5 x 0.5 square just under the ceiling, facing -y. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9" y="1.58" z="-0.7"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="15, 15, 15"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="0.5" y="0.25" z="-0.2"/>
        <float name="radius" value="0.25"/>
        <ref id="glass"/>
    </shape>
</scene>
