<?xml version="1.0" encoding="utf-8"?>
<!-- A glass sphere over a floor under an environment map and a point light, in Mitsuba 0.6
     syntax: bdpt with its 0.6 options, a halton sampler, hdrfilm's 0.6 options, a flat
     <spectrum> on an emitter (grey in Mitsuba 0.6's RGB build). -->
<scene version="0.6.0">
	<integrator type="bdpt">
		<integer name="maxDepth" value="8"/>
		<integer name="rrDepth" value="5"/>
		<boolean name="lightImage" value="true"/>
		<boolean name="sampleDirect" value="true"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="35"/>
		<string name="fovAxis" value="x"/>
		<transform name="toWorld">
			<lookat origin="0, 1.2, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="halton">
			<integer name="sampleCount" value="4"/>
			<integer name="scramble" value="0"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<string name="fileFormat" value="openexr"/>
			<string name="pixelFormat" value="rgb"/>
			<string name="componentFormat" value="float32"/>
			<boolean name="attachLog" value="true"/>
			<boolean name="highQualityEdges" value="false"/>
			<boolean name="banner" value="false"/>
			<rfilter type="gaussian">
				<float name="stddev" value="0.5"/>
			</rfilter>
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
			<rotate x="1" angle="-90"/>
			<scale value="4"/>
		</transform>
		<bsdf type="diffuse">
			<spectrum name="reflectance" value="0.5"/>
		</bsdf>
	</shape>

	<emitter type="point">
		<point name="position" x="1" y="3" z="1"/>
		<spectrum name="intensity" value="10"/>
		<float name="samplingWeight" value="2"/>
	</emitter>

	<emitter type="envmap">
		<string name="filename" value="../../../reference/textures/rgb.hdr"/>
		<float name="scale" value="0.5"/>
		<float name="gamma" value="1"/>
		<transform name="toWorld">
			<rotate y="1" angle="30"/>
		</transform>
	</emitter>
</scene>
