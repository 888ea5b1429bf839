<scene version="3.0.0">
    <!-- point_plane.pbrt by hand in Mitsuba 3's syntax, its world mirrored in x (Mitsuba's
         camera is right-handed, pbrt's left-handed). pbrt's default integrator is "volpath"
         of maxdepth 5: six path segments; its default filter a Gaussian of σ 0.5. -->
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="smaller"/>
        <float name="near_clip" value="1e-30"/>
        <transform name="to_world"><lookat origin="0, 3, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="gaussian"><float name="stddev" value="0.5"/></rfilter>
        </film>
    </sensor>
    <!-- I = (0.8, 0.6, 0.4) · 50 W / 4π. -->
    <emitter type="point">
        <point name="position" x="-0.5" y="2" z="0"/>
        <rgb name="intensity" value="3.1830988, 2.387324, 1.5915494"/>
    </emitter>
    <shape type="obj">
        <string name="filename" value="plane.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.5, 0.4"/></bsdf></bsdf>
    </shape>
</scene>
