<scene version="3.0.0">
    <!-- Every setting left to the command line, as Mitsuba's test scenes do:
         caustic render parameters.xml -D spp=4 -D ior=1.5 -D light=20 -->
    <integrator type="moment">
        <integrator type="volpath">
            <integer name="max_depth" value="6"/>
            <integer name="rr_depth" value="3"/>
        </integrator>
    </integrator>

    <sensor type="perspective">
        <string name="focal_length" value="35mm"/>
        <transform name="to_world">
            <rotate y="1" angle="180"/>
            <translate z="5"/>
        </transform>
        <sampler type="ldsampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="lanczos"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" value="1, 3, 2"/>
        <float name="intensity" value="$light"/>
    </emitter>

    <shape type="disk">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <bsdf type="twosided"><bsdf type="diffuse"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="-1, -1, 0"/>
        <point name="p1" value="-1, 0.5, 0"/>
        <float name="radius" value="0.3"/>
        <bsdf type="dielectric"><float name="int_ior" value="$ior"/></bsdf>
    </shape>
    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.6"/>
            <translate x="0.6" y="-0.4"/>
        </transform>
        <bsdf type="dielectric"><float name="int_ior" value="$ior"/></bsdf>
    </shape>
</scene>
