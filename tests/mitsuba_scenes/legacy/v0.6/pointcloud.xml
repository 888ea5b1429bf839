<?xml version="1.0" encoding="utf-8"?>
<!-- The Mitsuba 0.5 template that point-cloud renderers generate, cut to three points: an
     ldsampler, a rough plastic ground, coloured spheres, a rectangle light placed by lookat, and
     the template's rotation by 0° about no axis. -->
<scene version="0.5.0">
    <integrator type="path">
        <integer name="maxDepth" value="-1"/>
    </integrator>
    <sensor type="perspective">
        <float name="farClip" value="100"/>
        <float name="nearClip" value="0.1"/>
        <transform name="toWorld">
            <translate x="0" y="0" z="0"/>
            <rotate x="0" y="0" z="0" angle="0"/>
            <lookat origin="3,3,3" target="0,0,0" up="0,0,1"/>
        </transform>
        <float name="fov" value="25"/>
        <sampler type="ldsampler">
            <integer name="sampleCount" value="4"/>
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
        <float name="intIOR" value="1.46"/>
        <rgb name="diffuseReflectance" value="1,1,1"/> <!-- default 0.5 -->
    </bsdf>

    <shape type="sphere">
        <float name="radius" value="0.15"/>
        <transform name="toWorld">
            <translate x="0.2" y="-0.1" z="0.1"/>
            <scale value="0.7"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8,0.2,0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.15"/>
        <transform name="toWorld">
            <translate x="-0.2" y="0.2" z="0"/>
            <scale value="0.7"/>
        </transform>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="0.2 0.4 0.8"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <ref name="bsdf" id="surfaceMaterial"/>
        <transform name="toWorld">
            <scale x="10" y="10" z="10"/>
            <translate x="0" y="0" z="-0.5"/>
        </transform>
    </shape>

    <shape type="rectangle">
        <transform name="toWorld">
            <scale x="10" y="10" z="1"/>
            <lookat origin="-4,4,20" target="0,0,0" up="0,0,1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6,6,6"/>
        </emitter>
    </shape>
</scene>
