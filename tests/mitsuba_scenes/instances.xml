<scene version="3.0.0">
    <!-- One shapegroup placed three times, seen through an orthographic camera. -->
    <default name="spp" value="4"/>
    <path value="meshes"/>

    <sensor type="orthographic">
        <transform name="to_world">
            <scale value="2.5"/>
            <lookat origin="4, 5, 6" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="gaussian"><float name="stddev" value="0.4"/></rfilter>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" value="2, 6, 3"/>
        <rgb name="intensity" value="60"/>
    </emitter>
    <emitter type="spot">
        <rgb name="intensity" value="40"/>
        <float name="cutoff_angle" value="30"/>
        <transform name="to_world">
            <lookat origin="-3, 5, 0" target="0, 0, 0"/>
        </transform>
    </emitter>

    <shape type="shapegroup" id="ball-on-tile">
        <shape type="serialized">
            <string name="filename" value="ball_and_tile.serialized"/>
            <transform name="to_world">
                <scale value="0.4"/>
                <translate y="0.4"/>
            </transform>
            <bsdf type="dielectric">
                <float name="int_ior" value="1.5"/>
            </bsdf>
        </shape>
        <shape type="serialized">
            <string name="filename" value="ball_and_tile.serialized"/>
            <integer name="shape_index" value="1"/>
            <transform name="to_world">
                <scale value="0.6"/>
                <rotate x="1" angle="-90"/>
            </transform>
            <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
        </shape>
    </shape>

    <shape type="instance">
        <ref id="ball-on-tile"/>
    </shape>
    <shape type="instance">
        <ref id="ball-on-tile"/>
        <transform name="to_world"><translate x="1.5"/></transform>
    </shape>
    <shape type="instance">
        <ref id="ball-on-tile"/>
        <transform name="to_world"><scale x="1.5"/><rotate y="1" angle="30"/><translate x="-1.5" z="0.5"/></transform>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="10"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.01"/>
        </transform>
    </shape>
</scene>
