<scene version="3.0.0">
    <!-- A glass ball on a floor under a ceiling light, written as Mitsuba's documentation
         scenes are: a pinhole camera with a `focus_distance`, a film with a `banner`, and the
         light's area emitter defined once at the top and referred to from its shape (as
         Mitsuba's Cornell boxes do). The floor's texture is a BMP.
         Render: caustic render studio.xml (-D spp=16 -D res=256 for a larger image) -->
    <default name="spp" value="4"/>
    <default name="res" value="64"/>

    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="smaller"/>
        <float name="focus_distance" value="5.5"/>
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 2.5, 5" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <boolean name="banner" value="false"/>
            <rfilter type="tent"/>
        </film>
    </sensor>

    <emitter type="area" id="ceiling-light">
        <rgb name="radiance" value="12, 11, 9"/>
    </emitter>

    <!-- A spot projecting the ramp onto the floor, as Mitsuba's spot-light tests do. -->
    <emitter type="spot">
        <rgb name="intensity" value="6"/>
        <float name="cutoff_angle" value="25"/>
        <texture name="texture" type="bitmap">
            <string name="filename" value="textures/ramp8.bmp"/>
        </texture>
        <transform name="to_world">
            <lookat origin="1.5, 3, 1" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
    </emitter>

    <texture type="bitmap" id="ramp">
        <string name="filename" value="textures/ramp8.bmp"/>
        <transform name="to_uv">
            <scale value="2"/>
        </transform>
    </texture>

    <bsdf type="diffuse" id="floor">
        <ref name="reflectance" id="ramp"/>
    </bsdf>

    <shape type="rectangle" id="luminaire">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="90"/>
            <translate y="3"/>
        </transform>
        <ref id="ceiling-light"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="0" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
</scene>
