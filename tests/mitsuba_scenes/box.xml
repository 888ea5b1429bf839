<scene version="3.0.0">
    <!-- A closed box lit by a ceiling light, with a glass ball read from a serialized file.
         Render: caustic render box.xml (-D spp=16 -D res=256 for a larger image) -->
    <default name="spp" value="4"/>
    <default name="res" value="64"/>
    <default name="max_depth" value="8"/>

    <path value="fragments"/>
    <path value="meshes"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <include filename="sensor.xml"/>
    <include filename="materials.xml"/>

    <shape type="rectangle" id="floor-shape">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="2"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <translate y="1" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate x="1" angle="90"/>
            <translate y="1.99"/>
        </transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>

    <shape type="serialized">
        <string name="filename" value="ball_and_tile.serialized"/>
        <integer name="shape_index" value="0"/>
        <transform name="to_world">
            <scale value="0.35"/>
            <translate x="0.3" y="0.35" z="0.2"/>
        </transform>
        <ref id="glass"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.25" y="0.4" z="0.25"/>
            <rotate y="1" angle="20"/>
            <translate x="-0.45" y="0.4" z="-0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
