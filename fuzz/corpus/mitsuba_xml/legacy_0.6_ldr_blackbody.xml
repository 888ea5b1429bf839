<?xml version="1.0" encoding="utf-8"?>
<!-- An 8-bit render setup in Mitsuba 0.6 syntax: an ldrfilm with Reinhard tonemapping and an
     exposure, a blackbody area light, the progressive photon mapper with its 0.6 options. -->
<scene version="0.6.0">
	<integrator type="ppm">
		<integer name="maxDepth" value="5"/>
		<integer name="photonCount" value="200000"/>
		<float name="initialRadius" value="0.05"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="4"/>
		</sampler>
		<film type="ldrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<string name="tonemapMethod" value="reinhard"/>
			<float name="key" value="0.18"/>
			<float name="burn" value="0.1"/>
			<float name="exposure" value="1"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<scale value="0.5"/>
			<rotate x="1" angle="90"/>
			<translate y="2.5"/>
		</transform>
		<emitter type="area">
			<blackbody name="radiance" temperature="4500K" scale="0.001"/>
		</emitter>
	</shape>
</scene>
