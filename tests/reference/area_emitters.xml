<scene version="3.0.0">
    <!-- Area lights seen from the floor at grazing angles, direct light only (max_depth 2):
         - left: a square light facing down, 0.35 above the floor: the far floor sees it at
           10 to 20 degrees from its plane;
         - right: a light standing on the floor, its radiance a bitmap (textures/rgb8.png), so
           the floor in front of it sees it edge-on near its foot;
         - middle: an emitting sphere without a BSDF, which Mitsuba 3 makes black (it must not
           reflect the other lights).
         A shadow ray towards such a light that starts pushed off the floor but keeps the
         direction from the unpushed point meets the light's own plane early and counts the
         light as blocked (caustic before Ray::spawn_to aimed from the pushed point: the floor
         9 % dark, most at its far side). Mitsuba 3's render is area_emitters.exr
         (tests/bsdf_validation.rs compares). -->
    <default name="spp" value="4"/>
    <default name="max_depth" value="2"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 2.2" target="0, 0.2, -0.3" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.7" y="0.35" z="-0.2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="12, 10, 8"/>
        </emitter>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.4" y="0.2" z="1"/>
            <translate x="0.6" y="0.22" z="-0.8"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="textures/rgb8.png"/>
            </texture>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.1" y="0.15" z="0.3"/>
        <float name="radius" value="0.15"/>
        <emitter type="area">
            <rgb name="radiance" value="2, 2, 2"/>
        </emitter>
    </shape>
</scene>
