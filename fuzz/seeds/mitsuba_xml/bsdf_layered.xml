<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba's principled BSDF and the BSDFs made of others, under a square area light: a
     principled plastic (red, roughness 0.4), a principled gold metal (metallic 1,
     roughness 0.3, anisotropic 0 as the shapes' tangents are not compared), a principled
     coated paint (clearcoat 1, sheen 0.5, spec_tint 0.5), a blend of white diffuse and rough
     copper (weight 0.5); behind them a leaf-green cut-out (mask, opacity 0.6, over a
     two-sided diffuse) and a two-sided panel, diffuse orange on its front and rough aluminium
     on its back, shown twice, once from each side. Rendered by Mitsuba 3 `path`. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="6"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="48"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2.0, 6.5" target="0, 0.8, 0" up="0, 1, 0"/>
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

    <bsdf type="twosided" id="panel">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.4, 0.1"/>
        </bsdf>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </bsdf>

    <shape type="rectangle"> <!-- floor -->
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45, 0.45, 0.45"/>
        </bsdf>
    </shape>
    <shape type="rectangle"> <!-- back wall z = -3 -->
        <transform name="to_world">
            <scale value="6"/>
            <translate z="-3"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
        </bsdf>
    </shape>

    <shape type="rectangle"> <!-- light -->
        <transform name="to_world">
            <scale value="0.8"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5" y="4.2" z="2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="12, 12, 12"/>
        </emitter>
    </shape>

    <shape type="sphere">
        <point name="center" x="-2.4" y="0.6" z="0.6"/>
        <float name="radius" value="0.6"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.8, 0.1, 0.1"/>
            <float name="roughness" value="0.4"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.6" z="0.6"/>
        <float name="radius" value="0.6"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.95, 0.7, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.6" z="0.6"/>
        <float name="radius" value="0.6"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.1, 0.3, 0.7"/>
            <float name="roughness" value="0.5"/>
            <float name="clearcoat" value="1"/>
            <float name="clearcoat_gloss" value="0.8"/>
            <float name="sheen" value="0.5"/>
            <float name="spec_tint" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.6" z="0.6"/>
        <float name="radius" value="0.6"/>
        <bsdf type="blendbsdf">
            <float name="weight" value="0.5"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
            </bsdf>
            <bsdf type="roughconductor">
                <string name="material" value="Cu"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
            </bsdf>
        </bsdf>
    </shape>

    <!-- Cut-out: 1.4 x 1.4 square at z = -1.2, facing the camera. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.7"/>
            <translate x="-1.0" y="1.4" z="-1.2"/>
        </transform>
        <bsdf type="mask">
            <float name="opacity" value="0.6"/>
            <bsdf type="twosided">
                <bsdf type="diffuse">
                    <rgb name="reflectance" value="0.2, 0.6, 0.1"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>

    <!-- The two-sided panel, front towards the camera on the left, back on the right. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="20"/>
            <translate x="0.8" y="1.4" z="-1.5"/>
        </transform>
        <ref id="panel"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="200"/>
            <translate x="2.2" y="1.4" z="-1.5"/>
        </transform>
        <ref id="panel"/>
    </shape>
</scene>
