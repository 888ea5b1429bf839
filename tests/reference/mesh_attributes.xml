<scene version="3.0.0">
    <!-- Mesh attributes as textures, under a white directional light straight down the camera's
         axis with irradiance π, so that a diffuse surface's radiance is its reflectance:
         - left: a PLY's vertex colours (vertex_color) as a diffuse reflectance; the left square's
           vertices are all pure red;
         - middle: a PLY's face colours (face_color), constant on each of its two triangles;
         - right: a "rawconstant" reflectance on a rectangle.
         The meshes are in ../mitsuba_scenes/meshes/; their colours are float `r g b`, which Mitsuba 3.9.1 reads as
         caustic does. Mitsuba 3's render of it is mesh_attributes.exr (tests/bsdf_validation.rs compares); the
         same scene as tests/mitsuba_scenes/attributes.xml with `path` at max_depth 2 (direct light) -->
    <default name="spp" value="4"/>
    <default name="max_depth" value="2"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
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

    <emitter type="directional">
        <vector name="direction" value="0, 0, -1"/>
        <rgb name="irradiance" value="3.14159265, 3.14159265, 3.14159265"/>
    </emitter>

    <texture type="mesh_attribute" id="vertex-colours">
        <string name="name" value="vertex_color"/>
    </texture>

    <shape type="ply">
        <string name="filename" value="../mitsuba_scenes/meshes/vertex_colors.ply"/>
        <bsdf type="diffuse">
            <ref name="reflectance" id="vertex-colours"/>
        </bsdf>
    </shape>

    <shape type="ply">
        <string name="filename" value="../mitsuba_scenes/meshes/face_colors.ply"/>
        <bsdf type="diffuse">
            <texture type="mesh_attribute" name="reflectance">
                <string name="name" value="face_color"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
            <translate x="1.2"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="rawconstant" name="reflectance">
                <vector name="value" x="0.25" y="0.5" z="0.75"/>
            </texture>
        </bsdf>
    </shape>
</scene>
