<scene version="3.0.0">
    <!-- instances.pbrt by hand in Mitsuba 3's syntax, its world mirrored in x (Mitsuba's
         camera is right-handed, pbrt's left-handed): each instance's transform M·T·M, with M
         the mirror. pbrt's maxdepth 4 is five path segments. -->
    <integrator type="path"><integer name="max_depth" value="5"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <string name="fov_axis" value="smaller"/>
        <float name="near_clip" value="1e-30"/>
        <transform name="to_world"><lookat origin="-3, 4, 5" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="30"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="directional">
        <vector name="direction" x="1" y="-3" z="-2"/>
        <rgb name="irradiance" value="2, 2, 2"/>
    </emitter>
    <emitter type="constant"><rgb name="radiance" value="0.2, 0.2, 0.25"/></emitter>

    <shape type="obj">
        <string name="filename" value="floor.obj"/>
        <boolean name="face_normals" value="true"/>
        <bsdf type="twosided">
            <bsdf type="plastic">
                <rgb name="diffuse_reflectance" value="0.2, 0.4, 0.7"/>
                <float name="int_ior" value="1.5"/>
                <float name="ext_ior" value="1"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="shapegroup" id="pyramid">
        <shape type="ply">
            <string name="filename" value="pyramid_mirrored.ply"/>
            <boolean name="face_normals" value="true"/>
            <bsdf type="twosided">
                <!-- pbrt's default conductor is copper; α = √0.1. -->
                <bsdf type="roughconductor">
                    <string name="material" value="Cu"/>
                    <string name="distribution" value="ggx"/>
                    <float name="alpha" value="0.31622776"/>
                </bsdf>
            </bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0" y="1.25" z="0"/>
            <float name="radius" value="0.25"/>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.6, 0.2"/></bsdf></bsdf>
        </shape>
    </shape>

    <shape type="instance"><ref id="pyramid"/></shape>
    <shape type="instance">
        <ref id="pyramid"/>
        <transform name="to_world"><rotate y="1" angle="-30"/><translate x="-1.5" z="-1"/></transform>
    </shape>
    <shape type="instance">
        <ref id="pyramid"/>
        <transform name="to_world"><scale value="0.7"/><translate x="1.5" z="0.5"/></transform>
    </shape>
</scene>
