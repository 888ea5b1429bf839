<?xml version="1.0" encoding="utf-8"?>
<!-- Textures in Mitsuba 0.6 syntax: a bitmap floor tiled by uscale/vscale/uoffset (with 0.6's
     default EWA filtering and per-axis wrap modes), a checkerboard sphere, the direct
     integrator's sample counts, an ldsampler whose count 0.6 rounds up to a power of two. -->
<scene version="0.6.0">
	<integrator type="direct">
		<integer name="shadingSamples" value="2"/>
		<boolean name="strictNormals" value="true"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="toWorld">
			<lookat origin="0, 2, 4" target="0, 0.3, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="ldsampler">
			<integer name="sampleCount" value="3"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<texture type="bitmap" id="tiles">
		<string name="filename" value="../../textures/rgb8.png"/>
		<string name="wrapModeU" value="repeat"/>
		<string name="wrapModeV" value="repeat"/>
		<float name="uscale" value="4"/>
		<float name="vscale" value="4"/>
		<float name="uoffset" value="0.25"/>
	</texture>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<ref name="reflectance" id="tiles"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0" y="0.6" z="0"/>
		<float name="radius" value="0.6"/>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.8, 0.2, 0.1"/>
				<rgb name="color1" value="0.1, 0.2, 0.8"/>
				<float name="uscale" value="8"/>
				<float name="vscale" value="4"/>
			</texture>
		</bsdf>
	</shape>

	<emitter type="directional">
		<vector name="direction" x="-0.3" y="-1" z="-0.5"/>
		<rgb name="irradiance" value="3"/>
	</emitter>
</scene>
