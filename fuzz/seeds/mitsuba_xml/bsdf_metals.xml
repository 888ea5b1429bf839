<?xml version="1.0" encoding="utf-8"?>
<!-- Rough metals and plastics lit by a square area light: a rough gold sphere (GGX,
     alpha 0.2, Mitsuba's "Au"), a rough copper one (Beckmann, alpha 0.1, "Cu"), a red
     rough plastic (GGX 0.3, nonlinear) and a blue smooth plastic, on a grey floor before a
     white wall. Each shows its highlight of the light and its reflection of the floor.
     Rendered by Mitsuba 3 `path` (see README.md). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="6"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="42"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 6.5" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
    </bsdf>
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
    </bsdf>

    <shape type="rectangle"> <!-- floor y = 0, 12 x 12, faces +y -->
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle"> <!-- back wall z = -2, faces +z -->
        <transform name="to_world">
            <scale value="6"/>
            <translate z="-2"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- Light: 1.6 x 1.6 square at y = 4, above and in front of the spheres, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.8"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5" y="4" z="2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 12, 12"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-2.25" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.75" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.75" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <rgb name="diffuse_reflectance" value="0.7, 0.1, 0.08"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.25" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.6"/>
        </bsdf>
    </shape>
</scene>
