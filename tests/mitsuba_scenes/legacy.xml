<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 0.5's dialect: camelCase names (`maxDepth`, `fovAxis`, `toWorld`, `intIOR`,
     `sampleCount`) read as their snake_case ones; the light is the RGB Mitsuba 3 made of this
     file's former flat <spectrum value="15"/> (0.6 reads that as grey), so its image stays. -->
<scene version="0.5.0">
    <integrator type="path">
        <integer name="maxDepth" value="5"/>
        <integer name="rrDepth" value="4"/>
    </integrator>

    <sensor type="perspective">
        <string name="fovAxis" value="x"/>
        <float name="fov" value="40"/>
        <float name="nearClip" value="0.05"/>
        <transform name="toWorld">
            <lookat origin="0, 2, 4" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sampleCount" value="4"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="32"/>
            <integer name="height" value="24"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="sphere">
        <point name="center" x="0" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="dielectric">
            <float name="intIOR" value="1.5"/>
            <string name="extIOR" value="air"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="toWorld">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="roughplastic">
            <rgb name="diffuseReflectance" value="0.4, 0.45, 0.5"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>

    <emitter type="point">
        <point name="position" x="1" y="3" z="1"/>
        <rgb name="intensity" value="18.07191, 14.224365, 13.63374"/>
    </emitter>
</scene>
