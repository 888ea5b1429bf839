<!-- Every BSDF caustic reads, each under an id, as a scene's material library is written. The
     textures are found through the including scene's <path>. -->
<scene version="3.0.0">
    <texture type="bitmap" id="colours">
        <string name="filename" value="rgb8.png"/>
        <string name="filter_type" value="nearest"/>
    </texture>
    <texture type="checkerboard" id="checks">
        <rgb name="color0" value="0.8, 0.8, 0.8"/>
        <rgb name="color1" value="0.1, 0.1, 0.1"/>
        <transform name="to_uv"><scale x="8" y="4"/></transform>
    </texture>

    <bsdf type="diffuse" id="b_diffuse"><ref name="reflectance" id="colours"/></bsdf>
    <bsdf type="dielectric" id="b_dielectric"><string name="int_ior" value="water"/></bsdf>
    <bsdf type="thindielectric" id="b_thindielectric">
        <rgb name="specular_transmittance" value="0.7, 0.9, 0.8"/>
    </bsdf>
    <bsdf type="roughdielectric" id="b_roughdielectric">
        <string name="distribution" value="ggx"/>
        <float name="alpha_u" value="0.05"/>
        <float name="alpha_v" value="0.3"/>
    </bsdf>
    <bsdf type="conductor" id="b_conductor"><string name="material" value="Cu"/></bsdf>
    <bsdf type="roughconductor" id="b_roughconductor">
        <spectrum name="eta" value="400:0.2, 500:0.9, 600:1.1, 700:1.3"/>
        <spectrum name="k" value="400:3.9, 500:2.4, 600:2.2, 700:2.0"/>
        <ref name="alpha" id="checks"/>
    </bsdf>
    <bsdf type="plastic" id="b_plastic">
        <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.7"/>
        <boolean name="nonlinear" value="true"/>
    </bsdf>
    <bsdf type="roughplastic" id="b_roughplastic">
        <string name="distribution" value="beckmann"/>
        <float name="alpha" value="0.2"/>
        <ref name="diffuse_reflectance" id="checks"/>
    </bsdf>
    <bsdf type="principled" id="b_principled">
        <ref name="base_color" id="colours"/>
        <float name="metallic" value="0.3"/>
        <float name="roughness" value="0.4"/>
        <float name="clearcoat" value="0.5"/>
        <float name="sheen" value="0.3"/>
        <float name="spec_trans" value="0.2"/>
    </bsdf>
    <bsdf type="principledthin" id="b_principledthin">
        <ref name="base_color" id="colours"/>
        <float name="roughness" value="0.3"/>
        <float name="spec_trans" value="0.6"/>
        <texture name="diff_trans" type="checkerboard">
            <float name="color0" value="0.4"/>
            <float name="color1" value="1.4"/>
        </texture>
        <float name="sheen" value="0.4"/>
        <float name="flatness" value="0.5"/>
        <float name="eta" value="1.33"/>
    </bsdf>
    <bsdf type="blendbsdf" id="b_blend">
        <ref name="weight" id="checks"/>
        <ref id="b_diffuse"/>
        <ref id="b_roughconductor"/>
    </bsdf>
    <bsdf type="mask" id="b_mask">
        <float name="opacity" value="0.5"/>
        <bsdf type="twosided"><ref id="b_roughplastic"/></bsdf>
    </bsdf>
    <bsdf type="twosided" id="b_twosided">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.4, 0.1"/></bsdf>
        <bsdf type="roughconductor"><string name="material" value="Al"/></bsdf>
    </bsdf>
    <bsdf type="normalmap" id="b_normalmap">
        <texture name="normalmap" type="bitmap">
            <string name="filename" value="normals8.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <bsdf type="roughplastic"/>
    </bsdf>
    <bsdf type="bumpmap" id="b_bumpmap">
        <texture name="arbitrary" type="bitmap">
            <string name="filename" value="heights8.png"/>
            <boolean name="raw" value="true"/>
        </texture>
        <float name="scale" value="$bump"/>
        <ref id="b_conductor"/>
    </bsdf>
</scene>
