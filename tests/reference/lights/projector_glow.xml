<?xml version="1.0" encoding="utf-8"?>
<!-- A projector throws slide.png onto a diffuse back wall; a rectangle above the floor,
     facing down, emits the texture glow.png (a textured area light, seen by the camera at the
     top of the frame) onto the floor. Rendered by Mitsuba 3 `ptracer`
     (tests/reference/make_references.sh). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>
    <integrator type="ptracer">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 4" target="0, 0.9, 0" up="0, 1, 0"/>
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
    <emitter type="projector">
        <texture type="bitmap" name="irradiance">
            <string name="filename" value="slide.png"/>
        </texture>
        <float name="scale" value="4"/>
        <float name="fov" value="30"/>
        <transform name="to_world">
            <lookat origin="0.3, 1.1, 2.5" target="0, 1.1, -1" up="0, 1, 0"/>
        </transform>
    </emitter>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>
    <!-- Floor, y = 0, facing +y. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- Back wall, z = -1, facing +z. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <translate y="1" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- The glowing panel at y = 2, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.4"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5" y="2" z="0.2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0"/>
        </bsdf>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="glow.png"/>
            </texture>
        </emitter>
    </shape>
</scene>
