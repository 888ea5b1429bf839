<!-- The environment map seen directly, turned by its to_world: caustic's mapping of
     directions to texels against Mitsuba's. No shapes. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="8"/>
    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="100"/>
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="0.6, 0.35, -1" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="96"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
        <float name="scale" value="1.5"/>
        <transform name="to_world">
            <rotate y="1" angle="30"/>
            <rotate x="1" angle="-10"/>
        </transform>
    </emitter>
</scene>
