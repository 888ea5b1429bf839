<?xml version="1.0" encoding="utf-8"?>
<!-- Every BSDF of the library in fragments/bsdfs.xml, one a sphere, in a row of seven and a
     row of six, a thin principled sheet, on a checkerboard floor under an area light. `-D spp=..`, `-D bump=..`. -->
<scene version="3.0.0">
    <path value="textures"/>
    <default name="spp" value="4"/>
    <default name="bump" value="0.4"/>

    <include filename="fragments/bsdfs.xml"/>

    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 3, 9" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="24"/>
        </film>
    </sensor>

    <shape type="rectangle">
        <transform name="to_world"><scale value="8"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.5"/><rotate x="1" angle="90"/><translate y="6" z="2"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="10, 10, 10"/></emitter>
    </shape>

    <shape type="sphere"><point name="center" x="-4.2" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_diffuse"/></shape>
    <shape type="sphere"><point name="center" x="-2.8" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_dielectric"/></shape>
    <shape type="sphere"><point name="center" x="-1.4" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_roughdielectric"/></shape>
    <shape type="sphere"><point name="center" x="0" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_conductor"/></shape>
    <shape type="sphere"><point name="center" x="1.4" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_roughconductor"/></shape>
    <shape type="sphere"><point name="center" x="2.8" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_plastic"/></shape>
    <shape type="sphere"><point name="center" x="4.2" y="0.6" z="0"/><float name="radius" value="0.6"/><ref id="b_roughplastic"/></shape>
    <shape type="sphere"><point name="center" x="-3.5" y="0.6" z="-2"/><float name="radius" value="0.6"/><ref id="b_principled"/></shape>
    <shape type="sphere"><point name="center" x="-2.1" y="0.6" z="-2"/><float name="radius" value="0.6"/><ref id="b_blend"/></shape>
    <shape type="sphere"><point name="center" x="-0.7" y="0.6" z="-2"/><float name="radius" value="0.6"/><ref id="b_mask"/></shape>
    <shape type="sphere"><point name="center" x="0.7" y="0.6" z="-2"/><float name="radius" value="0.6"/><ref id="b_normalmap"/></shape>
    <shape type="sphere"><point name="center" x="2.1" y="0.6" z="-2"/><float name="radius" value="0.6"/><ref id="b_bumpmap"/></shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.6"/><rotate y="1" angle="30"/><translate x="3.5" y="0.7" z="-2"/>
        </transform>
        <ref id="b_twosided"/>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.5"/><translate x="3.5" y="1.6" z="-1"/>
        </transform>
        <ref id="b_thindielectric"/>
    </shape>
    <shape type="rectangle"> <!-- a thin principled sheet, lit from behind -->
        <transform name="to_world">
            <scale value="0.5"/><rotate y="1" angle="-20"/><translate x="-4.4" y="1.8" z="-1"/>
        </transform>
        <ref id="b_principledthin"/>
    </shape>
</scene>
