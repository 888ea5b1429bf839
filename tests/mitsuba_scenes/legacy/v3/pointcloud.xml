<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/pointcloud.xml in Mitsuba 3 syntax (its rotation by 0° left out). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="-1"/>
    </integrator>
    <sensor type="perspective">
        <float name="far_clip" value="100"/>
        <float name="near_clip" value="0.1"/>
        <transform name="to_world">
            <translate x="0" y="0" z="0"/>
            <lookat origin="3,3,3" target="0,0,0" up="0,0,1"/>
        </transform>
        <float name="fov" value="25"/>
        <sampler type="independent">
            <integer name="sample_count" value="4"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="gaussian"/>
            <boolean name="banner" value="false"/>
        </film>
    </sensor>

    <bsdf type="roughplastic" id="surfaceMaterial">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.05"/>
        <float name="int_ior" value="1.46"/>
        <rgb name="diffuse_reflectance" value="1,1,1"/>
    </bsdf>

    <shape type="sphere">
        <float name="radius" value="0.15"/>
        <transform name="to_world">
            <translate x="0.2" y="-0.1" z="0.1"/>
            <scale value="0.7"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8,0.2,0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.15"/>
        <transform name="to_world">
            <translate x="-0.2" y="0.2" z="0"/>
            <scale value="0.7"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.4, 0.8"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <ref name="bsdf" id="surfaceMaterial"/>
        <transform name="to_world">
            <scale x="10" y="10" z="10"/>
            <translate x="0" y="0" z="-0.5"/>
        </transform>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="10" y="10" z="1"/>
            <lookat origin="-4,4,20" target="0,0,0" up="0,0,1"/>
        </transform>
        <!-- 0.6 gave every shape the grey default BSDF; Mitsuba 3 gives an emitting one a black one -->
        <bsdf type="diffuse"/>
        <emitter type="area">
            <rgb name="radiance" value="6,6,6"/>
        </emitter>
    </shape>
</scene>
