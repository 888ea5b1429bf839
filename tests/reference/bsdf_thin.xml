<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba's thin principled BSDF (principledthin) under a square area light: on the left a
     lamp-shade sheet tilted back towards the light, which the camera sees lit through
     (diffuse transmission, diff_trans 1.6, warm base colour, roughness 0.5); in the middle a
     thin glossy shell (Mitsuba's documentation example: spec_trans 0.8, roughness 0.15,
     anisotropic 0.5, spec_tint 0.1, diff_trans 0.3, eta 1.33, red), whose floor and wall show
     through it unbent; on the right a diffuse sphere with sheen 0.8 (sheen_tint 0.5) and
     flatness 0.6; in front a nearly clear green pane (spec_trans 1, roughness 0.2, eta 1.5)
     standing on the floor, with its soft tinted shadow. Rendered by Mitsuba 3 `path`. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="max_depth" value="6"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="50"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2.0, 6.0" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/>
            <integer name="height" value="120"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="rectangle"> <!-- floor -->
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle"> <!-- back wall z = -2.5 -->
        <transform name="to_world">
            <scale value="6"/>
            <translate z="-2.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.7"/>
        </bsdf>
    </shape>

    <shape type="rectangle"> <!-- light, above and behind the objects, facing down -->
        <transform name="to_world">
            <scale value="0.9"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3" y="4.0" z="-1.2"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="14, 14, 14"/>
        </emitter>
    </shape>

    <shape type="rectangle"> <!-- lamp-shade sheet, tilted back 40° towards the light -->
        <transform name="to_world">
            <scale x="0.7" y="0.9" z="1"/>
            <rotate x="1" angle="-40"/>
            <translate x="-2.1" y="1.0" z="-0.4"/>
        </transform>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.95, 0.75, 0.45"/>
            <float name="roughness" value="0.5"/>
            <float name="diff_trans" value="1.6"/>
        </bsdf>
    </shape>

    <shape type="sphere"> <!-- glossy thin shell -->
        <point name="center" x="0" y="0.75" z="-0.3"/>
        <float name="radius" value="0.75"/>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.7, 0.1, 0.1"/>
            <float name="roughness" value="0.15"/>
            <float name="spec_tint" value="0.1"/>
            <float name="anisotropic" value="0.5"/>
            <float name="spec_trans" value="0.8"/>
            <float name="diff_trans" value="0.3"/>
            <float name="eta" value="1.33"/>
        </bsdf>
    </shape>

    <shape type="sphere"> <!-- sheen and flatness -->
        <point name="center" x="2.0" y="0.6" z="-0.5"/>
        <float name="radius" value="0.6"/>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.2, 0.35, 0.8"/>
            <float name="roughness" value="0.7"/>
            <float name="sheen" value="0.8"/>
            <float name="sheen_tint" value="0.5"/>
            <float name="flatness" value="0.6"/>
        </bsdf>
    </shape>

    <shape type="rectangle"> <!-- nearly clear green pane standing on the floor -->
        <transform name="to_world">
            <scale x="0.5" y="0.45" z="1"/>
            <rotate y="1" angle="25"/>
            <translate x="1.0" y="0.45" z="1.3"/>
        </transform>
        <bsdf type="principledthin">
            <rgb name="base_color" value="0.5, 0.9, 0.5"/>
            <float name="roughness" value="0.2"/>
            <float name="spec_trans" value="1"/>
            <float name="eta" value="1.5"/>
        </bsdf>
    </shape>
</scene>
