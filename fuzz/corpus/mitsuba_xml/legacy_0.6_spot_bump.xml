<?xml version="1.0" encoding="utf-8"?>
<!-- Perturbed and masked surfaces in Mitsuba 0.6 syntax: a bump map whose height is 0.6's
     "scale" texture over a bitmap, a mask, a three-sample <spectrum> (an RGB triple in 0.6's
     RGB build) and an HTML <rgb>, under a spot light, rendered by the adaptive integrator
     around a path tracer. -->
<scene version="0.6.0">
	<integrator type="adaptive">
		<float name="maxError" value="0.05"/>
		<float name="pValue" value="0.05"/>
		<integer name="maxSampleFactor" value="32"/>
		<integrator type="path">
			<integer name="maxDepth" value="4"/>
		</integrator>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1.5, 3.5" target="0, 0.3, 0" up="0, 1, 0"/>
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

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="2"/>
		</transform>
		<bsdf type="bumpmap">
			<texture type="scale">
				<float name="scale" value="0.5"/>
				<texture type="bitmap">
					<string name="filename" value="../../textures/heights8.png"/>
					<string name="filterType" value="nearest"/>
				</texture>
			</texture>
			<bsdf type="diffuse">
				<spectrum name="reflectance" value="0.2, 0.3, 0.4"/>
			</bsdf>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0" y="0.4" z="0"/>
		<float name="radius" value="0.4"/>
		<bsdf type="mask">
			<float name="opacity" value="0.6"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="#336699"/>
			</bsdf>
		</bsdf>
	</shape>

	<emitter type="spot">
		<transform name="toWorld">
			<lookat origin="1, 3, 1" target="0, 0, 0"/>
		</transform>
		<spectrum name="intensity" value="30"/>
		<float name="cutoffAngle" value="25"/>
	</emitter>
</scene>
