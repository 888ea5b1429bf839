<?xml version="1.0" encoding="utf-8"?>
<!-- Coated materials in Mitsuba 0.6 syntax: a smooth coating over a nested diffuse base (with
     its thickness and a zero absorption) and a rough coating over a diffuse base named by a
     <ref>, rendered by stochastic progressive photon mapping with its 0.6 options. -->
<scene version="0.6.0">
	<integrator type="sppm">
		<integer name="maxDepth" value="6"/>
		<integer name="photonCount" value="100000"/>
		<float name="initialRadius" value="0"/>
		<float name="alpha" value="0.7"/>
		<integer name="granularity" value="0"/>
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

	<bsdf type="diffuse" id="terracotta">
		<rgb name="reflectance" value="0.6, 0.3, 0.15"/>
	</bsdf>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="coating">
			<float name="intIOR" value="1.5"/>
			<float name="thickness" value="1"/>
			<rgb name="sigmaA" value="0"/>
			<rgb name="specularReflectance" value="0.9"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.2, 0.5, 0.3"/>
			</bsdf>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughcoating">
			<string name="distribution" value="ggx"/>
			<float name="alpha" value="0.2"/>
			<ref id="terracotta"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<emitter type="point">
		<point name="position" x="0" y="3" z="2"/>
		<rgb name="intensity" value="10"/>
	</emitter>
</scene>
