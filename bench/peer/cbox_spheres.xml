<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box of the Mitsuba 3 tutorials (a box [-1, 1]^3 open towards the camera,
     red wall at x = +1, green at x = -1, a 0.5 x 0.5 area light just under the ceiling) with
     a mirror sphere (radius 0.5) and a glass sphere (radius 0.25) standing on the floor: the
     same geometry, materials, light and camera as the tutorials' cbox.xml, written here with
     rectangles instead of OBJ meshes. 256 x 256. The peer benchmark (bench/peer) renders it
     with caustic (progressive) and with Mitsuba's `path`; its reference is `path` at high spp.
     A rectangle spans [-1, 1]^2 of its plane and faces +z before its transform. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="6"/>
    <default name="integrator" value="path"/>

    <integrator type="$integrator">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="smaller"/>
        <float name="fov" value="39.3077"/>
        <float name="near_clip" value="0.001"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world">
            <lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="tent"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>

    <!-- The light: 0.5 x 0.5 at y = 0.99, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate y="0.99"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

    <shape type="rectangle"> <!-- floor, y = -1, facing +y -->
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- ceiling, y = +1, facing -y -->
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- back wall, z = -1, facing +z -->
        <transform name="to_world">
            <translate z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle"> <!-- red wall, x = +1, facing -x -->
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle"> <!-- green wall, x = -1, facing +x -->
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- A perfect mirror (a conductor's defaults) and clear glass (a dielectric's: BK7 in
         air), both resting on the floor. -->
    <shape type="sphere">
        <point name="center" x="-0.3" y="-0.5" z="0.2"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.5" y="-0.75" z="-0.2"/>
        <float name="radius" value="0.25"/>
        <bsdf type="dielectric"/>
    </shape>
</scene>
