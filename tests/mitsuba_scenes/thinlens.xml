<scene version="3.0.0">
    <!-- Depth of field over meshes beside the scene: an OBJ without normals (shaded smooth
         with the normals Mitsuba computes), a PLY, and a faceted double-precision serialized
         ball; rendered with direct light only, emitters hidden, in a crop window. -->
    <integrator type="direct">
        <boolean name="hide_emitters" value="true"/>
    </integrator>

    <sensor type="thinlens">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="x"/>
        <float name="aperture_radius" value="0.05"/>
        <float name="focus_distance" value="4"/>
        <transform name="to_world">
            <lookat origin="0, 1.5, 4" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="multijitter">
            <integer name="sample_count" value="4"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="80"/>
            <integer name="height" value="60"/>
            <integer name="crop_offset_x" value="10"/>
            <integer name="crop_offset_y" value="5"/>
            <integer name="crop_width" value="60"/>
            <integer name="crop_height" value="50"/>
            <rfilter type="mitchell"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" value="0, 4, 2"/>
        <rgb name="intensity" value="30"/>
    </emitter>

    <shape type="obj">
        <string name="filename" value="meshes/pyramid.obj"/>
        <transform name="to_world">
            <translate x="-1.2"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="meshes/tile.ply"/>
        <transform name="to_world">
            <scale value="3"/>
        </transform>
    </shape>
    <shape type="serialized">
        <string name="filename" value="meshes/faceted_double.serialized"/>
        <transform name="to_world">
            <scale value="0.5"/>
            <translate x="1" y="0.5"/>
        </transform>
        <bsdf type="conductor"/>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.4, -1"/>
        <float name="radius" value="0.4"/>
        <boolean name="flip_normals" value="false"/>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter>
    </shape>
</scene>
