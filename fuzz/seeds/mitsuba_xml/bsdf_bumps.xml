<?xml version="1.0" encoding="utf-8"?>
<!-- Normal and bump maps lit by a square area light: a rough plastic sphere under a normal map
     (textures/normals8.png, raw, tiled 4 x 2 by `to_uv`), a rough gold sphere under the same
     map, a white diffuse sphere and a smooth blue plastic one under bump maps of
     textures/heights8.png (tiled 4 x 2 and 2 x 1, scale 0.6 and 0.3), and in front a
     bump-mapped orange diffuse tile lying on the floor, two-sided. The spheres' shading
     frames follow their dp/du as Mitsuba's do. Rendered by Mitsuba 3 `path` (see
     README.md). -->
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

    <texture type="bitmap" id="normals">
        <string name="filename" value="textures/normals8.png"/>
        <boolean name="raw" value="true"/>
        <transform name="to_uv">
            <scale x="4" y="2"/>
        </transform>
    </texture>
    <texture type="bitmap" id="heights">
        <string name="filename" value="textures/heights8.png"/>
        <boolean name="raw" value="true"/>
        <transform name="to_uv">
            <scale x="4" y="2"/>
        </transform>
    </texture>

    <shape type="rectangle"> <!-- floor y = 0, 12 x 12, faces +y -->
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>
    <shape type="rectangle"> <!-- back wall z = -2, faces +z -->
        <transform name="to_world">
            <scale value="6"/>
            <translate z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.7, 0.7"/>
        </bsdf>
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
        <point name="center" x="-2.4" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="normalmap">
            <ref name="normalmap" id="normals"/>
            <bsdf type="roughplastic">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
                <rgb name="diffuse_reflectance" value="0.7, 0.15, 0.1"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="normalmap">
            <ref name="normalmap" id="normals"/>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.15"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="bumpmap">
            <ref id="heights"/>
            <float name="scale" value="0.6"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="textures/heights8.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv">
                    <scale x="2" y="1"/>
                </transform>
            </texture>
            <float name="scale" value="0.3"/>
            <bsdf type="plastic">
                <rgb name="diffuse_reflectance" value="0.1, 0.25, 0.7"/>
            </bsdf>
        </bsdf>
    </shape>

    <!-- A 2.4 x 0.8 tile just above the floor in front of the spheres. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.2" y="0.4"/>
            <rotate x="1" angle="-90"/>
            <translate y="0.01" z="1.4"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="bumpmap">
                <ref id="heights"/>
                <float name="scale" value="0.05"/>
                <bsdf type="diffuse">
                    <rgb name="reflectance" value="0.8, 0.45, 0.1"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>
</scene>
