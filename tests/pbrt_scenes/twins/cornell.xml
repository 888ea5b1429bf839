<scene version="3.0.0">
    <!-- cornell.pbrt written by hand in Mitsuba 3's syntax. Mitsuba's camera is
         right-handed, pbrt's left-handed: the same picture needs the world mirrored in x,
         so every x here is the negative of the pbrt file's, and the red wall is at x = -1. -->
    <integrator type="path"><integer name="max_depth" value="7"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="smaller"/>
        <!-- pbrt's camera rays start at the eye; Mitsuba's near plane must be above 0. -->
        <float name="near_clip" value="1e-30"/>
        <transform name="to_world">
            <lookat origin="0, 1, 3.4" target="0, 1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="30"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="twosided" id="white"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf></bsdf>
    <bsdf type="twosided" id="red"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.1, 0.1"/></bsdf></bsdf>
    <bsdf type="twosided" id="green"><bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.7, 0.1"/></bsdf></bsdf>

    <shape type="obj"><string name="filename" value="cornell_floor.obj"/><boolean name="face_normals" value="true"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cornell_ceiling.obj"/><boolean name="face_normals" value="true"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cornell_back.obj"/><boolean name="face_normals" value="true"/><ref id="white"/></shape>
    <shape type="obj"><string name="filename" value="cornell_red.obj"/><boolean name="face_normals" value="true"/><ref id="red"/></shape>
    <shape type="obj"><string name="filename" value="cornell_green.obj"/><boolean name="face_normals" value="true"/><ref id="green"/></shape>

    <shape type="disk">
        <transform name="to_world">
            <scale x="0.3" y="0.3"/>
            <rotate x="1" angle="90"/>
            <translate y="1.99"/>
            <scale x="-1"/>
        </transform>
        <ref id="white"/>
        <emitter type="area"><rgb name="radiance" value="12, 12, 12"/></emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.3" y="0.35" z="0.1"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>
    </shape>
</scene>
