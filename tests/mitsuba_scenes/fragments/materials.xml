<scene version="3.0.0">
    <bsdf type="twosided" id="white">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.75"/></bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.1, 0.1"/></bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.5, 0.1"/></bsdf>
    </bsdf>
    <bsdf type="dielectric" id="glass">
        <string name="int_ior" value="bk7"/>
    </bsdf>
    <alias id="white" as="floor"/>
</scene>
