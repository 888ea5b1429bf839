<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 0.6's models without a Mitsuba 3 counterpart, in 0.6 syntax: a modified Phong BSDF
     and an Oren–Nayar rough diffuse floor (two-sided), rendered by the particle tracer. -->
<scene version="0.6.0">
	<integrator type="ptracer">
		<integer name="maxDepth" value="5"/>
		<integer name="granularity" value="200000"/>
		<boolean name="bruteForce" value="false"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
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
		<bsdf type="phong">
			<float name="exponent" value="30"/>
			<spectrum name="specularReflectance" value="0.25"/>
			<rgb name="diffuseReflectance" value="0.25"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="twosided">
			<bsdf type="roughdiffuse">
				<rgb name="reflectance" value="0.5, 0.45, 0.4"/>
				<float name="alpha" value="0.3"/>
				<boolean name="useFastApprox" value="false"/>
			</bsdf>
		</bsdf>
	</shape>

	<emitter type="spot">
		<transform name="toWorld">
			<lookat origin="0, 3, 1" target="0, 0, 0"/>
		</transform>
		<rgb name="intensity" value="20"/>
		<float name="cutoffAngle" value="30"/>
		<float name="beamWidth" value="20"/>
	</emitter>
</scene>
